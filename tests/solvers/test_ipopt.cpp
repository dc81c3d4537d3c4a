// Ipopt backend specifics: statuses, bad input, warm starts, reuse, quietness, threads, timing.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "quadmpc/solvers/ipopt_solver.hpp"
#include "quadmpc/solvers/qp_solver.hpp"
#include "solvers/qp_examples.hpp"

namespace quadmpc::solvers {
namespace {

const test::QpExample& example(const std::string& name) {
  static const std::vector<test::QpExample> all = test::all_qp_examples();
  for (const auto& ex : all)
    if (ex.name == name) return ex;
  throw std::runtime_error("no example " + name);
}

/// The MPC's shift: stage k of the guess is stage k + 1 of the previous answer, the last stage
/// repeated. Stages whose row counts differ from the new problem are fixed up by the backend.
ocp::OcpSolution shifted(const ocp::OcpSolution& s) {
  ocp::OcpSolution w = s;
  const int N = static_cast<int>(s.u.size());
  for (int k = 0; k < N; ++k) {
    w.x[k] = s.x[k + 1];
    w.s[k] = s.s[k + 1];
    w.mu_g[k] = s.mu_g[k + 1];
    w.mu_s[k] = s.mu_s[k + 1];
    w.mu_x_lb[k] = s.mu_x_lb[k + 1];
    w.mu_x_ub[k] = s.mu_x_ub[k + 1];
  }
  for (int k = 0; k + 1 < N; ++k) {
    w.u[k] = s.u[k + 1];
    w.pi[k] = s.pi[k + 1];
    w.mu_u_lb[k] = s.mu_u_lb[k + 1];
    w.mu_u_ub[k] = s.mu_u_ub[k + 1];
    w.nu[k] = s.nu[k + 1];
  }
  w.lam0 = s.pi[0];  // lam0 is the multiplier of x_0 = x0, and x_1's was pi_0
  return w;
}

/// x_1 of the model under the first input of sol: the next problem's initial state.
StateVector next_state(const ocp::OcpQp& qp, const ocp::OcpSolution& sol) {
  const ocp::Stage& st = qp.stages[0];
  return st.A * qp.x0 + st.B * sol.u[0] + st.b;
}

double max_abs_diff(const std::vector<InputVector>& a, const std::vector<InputVector>& b) {
  double d = 0.0;
  for (size_t k = 0; k < a.size(); ++k) d = std::max(d, (a[k] - b[k]).cwiseAbs().maxCoeff());
  return d;
}

TEST(IpoptSolver, RegistryAndNames) {
  auto solver = make_solver(SolverKind::kIpopt, SolverSettings{});
  ASSERT_NE(solver, nullptr);
  EXPECT_EQ(solver->name(), "ipopt");
  EXPECT_EQ(to_string(SolveStatus::kSolved), "solved");
  EXPECT_EQ(to_string(SolveStatus::kIterationLimit), "iteration_limit");
  EXPECT_EQ(to_string(SolveStatus::kInfeasible), "infeasible");
  EXPECT_EQ(to_string(SolveStatus::kNumericalError), "numerical_error");
  EXPECT_EQ(to_string(SolveError::kNone), "none");
  EXPECT_EQ(to_string(SolveError::kInvalidProblem), "invalid_problem");
}

TEST(IpoptSolver, NanDataIsInvalidProblemNotAnException) {
  auto solver = make_ipopt_solver(SolverSettings{});
  ocp::OcpSolution sol;
  {
    ocp::OcpQp qp = example("mixed_stage2_like_N10").qp;
    qp.stages[3].A(2, 5) = std::nan("");
    SolveResult r;
    ASSERT_NO_THROW(r = solver->solve(qp, nullptr, sol));
    EXPECT_EQ(r.error, SolveError::kInvalidProblem);
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.detail.find("stages[3].A"), std::string::npos) << r.detail;
    EXPECT_EQ(sol.x.size(), 11u);  // still sized for the caller
  }
  {
    ocp::OcpQp qp = example("unconstrained_N10").qp;
    qp.x0(0) = std::nan("");
    EXPECT_EQ(solver->solve(qp, nullptr, sol).error, SolveError::kInvalidProblem);
  }
  {
    ocp::OcpQp qp;  // horizon 0, no stages
    EXPECT_EQ(solver->solve(qp, nullptr, sol).error, SolveError::kInvalidProblem);
  }
  // The solver object is still usable afterwards.
  EXPECT_EQ(solver->solve(example("unconstrained_N10").qp, nullptr, sol).status,
            SolveStatus::kSolved);
}

TEST(IpoptSolver, IterationLimitIsAStatus) {
  SolverSettings settings;
  settings.max_iterations = 1;
  auto solver = make_ipopt_solver(settings);
  ocp::OcpSolution sol;
  const test::QpExample& ex = example("mixed_stage2_like_N10");
  const SolveResult r = solver->solve(ex.qp, nullptr, sol);
  EXPECT_EQ(r.status, SolveStatus::kIterationLimit) << r.detail;
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.detail, "Maximum_Iterations_Exceeded");
  EXPECT_FALSE(r.ok());
  EXPECT_GT(r.residuals.max(), 1e-3);  // the returned iterate is not an optimum
  ASSERT_EQ(sol.x.size(), 11u);
}

TEST(IpoptSolver, InfeasibleIsAStatus) {
  auto solver = make_ipopt_solver(SolverSettings{});
  ocp::OcpSolution sol;
  const SolveResult r = solver->solve(example("infeasible_contradictory_halfplanes_N10").qp,
                                      nullptr, sol);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible) << r.detail;
  EXPECT_EQ(r.detail, "Infeasible_Problem_Detected");
}

TEST(IpoptSolver, PrintsNothingUnlessVerbose) {
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  {
    auto solver = make_ipopt_solver(SolverSettings{});
    ocp::OcpSolution sol;
    solver->solve(example("mixed_stage2_like_N10").qp, nullptr, sol);
  }
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

TEST(IpoptSolver, OneObjectSolvesProblemsOfChangingSize) {
  auto solver = make_ipopt_solver(SolverSettings{});
  ocp::OcpSolution sol;
  for (const char* name : {"soft_halfplane_exact_N10", "mixed_stage2_like_N30",
                           "unconstrained_N10", "terminal_ellipsoid_active_N30",
                           "soft_halfplane_exact_N10"}) {
    const test::QpExample& ex = example(name);
    const SolveResult r = solver->solve(ex.qp, nullptr, sol);
    ASSERT_EQ(r.status, SolveStatus::kSolved) << name << ": " << r.detail;
    EXPECT_LT(r.residuals.max(), 1e-6 * test::residual_scale(ex.qp, sol)) << name;
    EXPECT_EQ(sol.x.size(), static_cast<size_t>(ex.qp.horizon + 1));
  }
}

TEST(IpoptSolver, InputFixedByEqualBounds) {
  // u_lb == u_ub: Ipopt's fixed_variable_treatment must still give the bound multipliers.
  ocp::OcpQp qp = example("input_bounds_active_N10").qp;
  qp.stages[2].u_lb(1) = qp.stages[2].u_ub(1) = 0.3;
  auto solver = make_ipopt_solver(SolverSettings{});
  ocp::OcpSolution sol;
  const SolveResult r = solver->solve(qp, nullptr, sol);
  ASSERT_EQ(r.status, SolveStatus::kSolved) << r.detail;
  EXPECT_NEAR(sol.u[2](1), 0.3, 1e-9);
  EXPECT_LT(r.residuals.max(), 1e-6 * test::residual_scale(qp, sol));
}

/// Runs the MPC loop on ex for steps steps (the model as plant), warm or cold.
struct LoopStats {
  std::vector<int> iterations;
  std::vector<double> times_ms;
  std::vector<std::vector<InputVector>> inputs;
  int failures = 0;
};
LoopStats closed_loop(const test::QpExample& ex, int steps, bool warm) {
  SolverSettings settings;
  settings.warm_start = warm;
  auto solver = make_ipopt_solver(settings);
  ocp::OcpQp qp = ex.qp;
  ocp::OcpSolution sol, guess;
  LoopStats stats;
  for (int t = 0; t < steps; ++t) {
    const SolveResult r = solver->solve(qp, t > 0 ? &guess : nullptr, sol);
    if (r.status != SolveStatus::kSolved) ++stats.failures;
    stats.iterations.push_back(r.iterations);
    stats.times_ms.push_back(r.solve_time_ms);
    stats.inputs.push_back(sol.u);
    guess = shifted(sol);
    qp.x0 = next_state(qp, sol);
  }
  return stats;
}

TEST(IpoptSolver, WarmStartReducesIterationsOnShiftedProblems) {
  for (const char* name : {"mixed_stage2_like_N10", "soft_halfplane_exact_N30"}) {
    const test::QpExample& ex = example(name);
    const int steps = 8;
    const LoopStats cold = closed_loop(ex, steps, false);
    const LoopStats warm = closed_loop(ex, steps, true);
    EXPECT_EQ(cold.failures, 0) << name;
    EXPECT_EQ(warm.failures, 0) << name;
    int cold_iters = 0, warm_iters = 0;
    for (int t = 1; t < steps; ++t) {  // step 0 is cold in both loops
      cold_iters += cold.iterations[t];
      warm_iters += warm.iterations[t];
      // Same problems, same answers (to the solver's accuracy).
      EXPECT_LT(max_abs_diff(cold.inputs[t], warm.inputs[t]), 1e-5) << name << " t = " << t;
    }
    EXPECT_LT(warm_iters, cold_iters) << name;
    std::printf("  %-28s iterations over %d shifted solves: cold %d, warm %d\n", name,
                steps - 1, cold_iters, warm_iters);
  }
}

TEST(IpoptSolver, WarmStartOfTheWrongHorizonFallsBackToCold) {
  auto solver = make_ipopt_solver(SolverSettings{});
  ocp::OcpSolution sol10, sol30;
  ASSERT_TRUE(solver->solve(example("mixed_stage2_like_N10").qp, nullptr, sol10).ok());
  const test::QpExample& ex = example("mixed_stage2_like_N30");
  const SolveResult r = solver->solve(ex.qp, &sol10, sol30);
  EXPECT_EQ(r.status, SolveStatus::kSolved) << r.detail;
  EXPECT_LT(r.residuals.max(), 1e-6 * test::residual_scale(ex.qp, sol30));
}

// Separate solver objects in separate threads give the sequential answers bit for bit. Without
// the backend's process-wide MUMPS lock this crashes (SIGSEGV in dmumps_load_update, or a
// Fortran runtime error "Attempt to DEALLOCATE unallocated 'load_flops'" that exits): Debian's
// sequential MUMPS is not thread-safe. Measured once with 4 threads x 200 solves; 4 x 25 here.
TEST(IpoptThreads, ConcurrentSolversMatchSequentialAnswers) {
  std::vector<const test::QpExample*> exs;
  static const std::vector<test::QpExample> all = test::all_qp_examples();
  for (const auto& ex : all)
    if (ex.name.ends_with("_N10")) exs.push_back(&ex);
  constexpr int kThreads = 4, kSolves = 25;
  struct Answer {
    std::vector<StateVector> x;
    int iterations;
    SolveStatus status;
  };
  auto run = [&](int t, std::vector<Answer>& out) {
    auto solver = make_ipopt_solver(SolverSettings{});
    ocp::OcpSolution sol;
    for (int i = 0; i < kSolves; ++i) {
      ocp::OcpQp qp = exs[(i + t) % exs.size()]->qp;
      qp.x0(0) += 1e-3 * ((7 * i + t) % 13);  // no two threads solve the very same sequence
      const SolveResult r = solver->solve(qp, nullptr, sol);
      out.push_back({sol.x, r.iterations, r.status});
    }
  };
  std::vector<std::vector<Answer>> sequential(kThreads), parallel(kThreads);
  for (int t = 0; t < kThreads; ++t) run(t, sequential[t]);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) threads.emplace_back(run, t, std::ref(parallel[t]));
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t)
    for (int i = 0; i < kSolves; ++i) {
      const Answer& a = sequential[t][i];
      const Answer& b = parallel[t][i];
      EXPECT_EQ(a.status, b.status);
      EXPECT_EQ(a.iterations, b.iterations);
      ASSERT_EQ(a.x.size(), b.x.size());
      for (size_t k = 0; k < a.x.size(); ++k) EXPECT_EQ(a.x[k], b.x[k]) << t << " " << i;
    }
}

// Solve times, cold and warm, in a closed loop (the model as plant). Printed, not asserted
// (machine-dependent); solve_time_ms is steady_clock around OptimizeTNLP.
TEST(IpoptTiming, ClosedLoopColdAndWarm) {
  for (const char* name : {"mixed_stage2_like_N10", "mixed_stage2_like_N30"}) {
    const test::QpExample& ex = example(name);
    const int steps = 20;
    for (bool warm : {false, true}) {
      LoopStats s = closed_loop(ex, steps, warm);
      std::vector<double> t(s.times_ms.begin() + 1, s.times_ms.end());
      std::sort(t.begin(), t.end());
      double iters = 0;
      for (int i = 1; i < steps; ++i) iters += s.iterations[i];
      std::printf("  %-24s %s: median %6.2f ms, min %6.2f ms, max %6.2f ms, %.1f iterations\n",
                  name, warm ? "warm" : "cold", t[t.size() / 2], t.front(), t.back(),
                  iters / (steps - 1));
      EXPECT_EQ(s.failures, 0);
    }
  }
}

}  // namespace
}  // namespace quadmpc::solvers
