// The riccati backend's own cases (the shared QP library is test_backend_library.cpp):
// unconstrained = finite-horizon LQR, every constraint kind, seeded random QPs, warm start,
// iteration limit and bad input.
#include <gtest/gtest.h>

#include <functional>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/sim/controller_design.hpp"
#include "quadmpc/sim/record_qps.hpp"
#include "quadmpc/solvers/qp_solver.hpp"
#include "quadmpc/solvers/riccati_solver.hpp"
#include "solvers/kkt_expect.hpp"
#include "solvers/test_riccati_problems.hpp"

namespace quadmpc::solvers {
namespace {

// The riccati backend's tolerance is relative to the cost gradients and multipliers (like
// test::residual_scale); 1e-8 is the default of SolverSettings and what the loop uses.
constexpr double kRiccatiTol = 1e-8;
// KKT residuals relative to test::residual_scale (1 + largest cost term or multiplier).
constexpr double kRelativeKktTol = 1e-7;

SolverSettings tight_settings() {
  SolverSettings s;
  s.tolerance = kRiccatiTol;
  s.max_iterations = 100;
  return s;
}

void expect_kkt(const ocp::OcpQp& qp, const ocp::OcpSolution& sol, const SolveResult& result,
                double rel_tol = kRelativeKktTol) {
  test::expect_kkt(qp, sol, result, rel_tol);
}

// ----------------------------------------------------------------------------------------
// Unconstrained = finite-horizon LQR, computed here by the textbook recursion.

TEST(Riccati, UnconstrainedEqualsLqr) {
  riccati_test::HoverOptions o;
  o.halfplanes = 0;
  o.terminal = false;
  o.input_bounds = false;
  o.tilt_bounds = false;
  for (int N : {1, 10, 30}) {
    o.horizon = N;
    ocp::OcpQp qp = riccati_test::hover_problem(o);
    qp.x0 << 0.3, -0.2, 0.1, 0.0, 0.1, 0.0, 0.05, -0.05, 0.0, 0.1;
    for (auto& st : qp.stages) st.q.setZero();  // regulate to the origin: u = -K x
    // P_N = Q_N; K = (R + B'PB)^-1 B'PA; P = Q + A'P(A - BK).
    std::vector<GainMatrix> K(N);
    StateMatrix P = qp.stages[N].Q;
    for (int k = N - 1; k >= 0; --k) {
      const ocp::Stage& st = qp.stages[k];
      const InputWeightMatrix H = st.R + st.B.transpose() * P * st.B;
      K[k] = H.ldlt().solve(st.B.transpose() * P * st.A);
      P = st.Q + st.A.transpose() * P * (st.A - st.B * K[k]);
    }
    auto solver = make_riccati_solver(tight_settings());
    ocp::OcpSolution sol;
    const SolveResult result = solver->solve(qp, nullptr, sol);
    ASSERT_EQ(result.status, SolveStatus::kSolved) << result.detail;
    EXPECT_LE(result.iterations, 2);  // no inequalities: one Newton step is exact
    StateVector x = qp.x0;
    for (int k = 0; k < N; ++k) {
      const InputVector u = -K[k] * x;
      EXPECT_LT((sol.u[k] - u).lpNorm<Eigen::Infinity>(), 1e-9) << "N = " << N << ", k = " << k;
      x = qp.stages[k].A * x + qp.stages[k].B * u;
    }
    expect_kkt(qp, sol, result, 1e-9);
  }
}

// ----------------------------------------------------------------------------------------
// Own cases, one per constraint kind, on the hover problem of test_riccati_problems.hpp.

int count_active_rows(const ocp::OcpQp& qp, const ocp::OcpSolution& sol) {
  int n = 0;
  for (int k = 0; k <= qp.horizon; ++k)
    for (int i = 0; i < qp.stages[k].num_general(); ++i) n += sol.mu_g[k](i) > 1e-6;
  return n;
}

int count_active_bounds(const ocp::OcpQp& qp, const ocp::OcpSolution& sol) {
  int n = 0;
  for (int k = 0; k <= qp.horizon; ++k) {
    n += (sol.mu_x_lb[k].array() > 1e-6).count() + (sol.mu_x_ub[k].array() > 1e-6).count();
    if (k < qp.horizon)
      n += (sol.mu_u_lb[k].array() > 1e-6).count() + (sol.mu_u_ub[k].array() > 1e-6).count();
  }
  return n;
}

TEST(Riccati, HoverActiveBoundsHalfplanesAndTerminalSet) {
  for (int N : {10, 30}) {
    for (bool soft : {false, true}) {
      riccati_test::HoverOptions o;
      o.horizon = N;
      o.soft = soft;
      const ocp::OcpQp qp = riccati_test::hover_problem(o);
      auto solver = make_riccati_solver(tight_settings());
      ocp::OcpSolution sol;
      const SolveResult result = solver->solve(qp, nullptr, sol);
      ASSERT_EQ(result.status, SolveStatus::kSolved) << result.detail;
      expect_kkt(qp, sol, result);
      EXPECT_GT(count_active_rows(qp, sol), 0) << "N = " << N;
      EXPECT_GT(count_active_bounds(qp, sol), 0) << "N = " << N;
      EXPECT_GT(sol.mu_terminal, 1e-3) << "terminal set not active";
      const StateVector e = sol.x[N] - qp.terminal.center;
      EXPECT_NEAR(e.dot(qp.terminal.P * e), qp.terminal.level, 1e-6);
      for (int k = 0; k <= N; ++k) {
        // Weight 1e3 is an exact penalty here: the slacks stay at zero.
        if (sol.s[k].size() > 0) {
          EXPECT_LT(sol.s[k].maxCoeff(), 1e-8);
        }
      }
    }
  }
}

TEST(Riccati, SoftRowsAbsorbAnInfeasibleHalfplane) {
  // x <= -1 from stage 5 on cannot hold while the target pulls to x > 0 ... unless it is
  // soft with a small weight: then the slack carries it and the solve still succeeds.
  riccati_test::HoverOptions o;
  o.halfplanes = 0;
  o.horizon = 20;
  ocp::OcpQp qp = riccati_test::hover_problem(o);
  for (int k = 5; k <= o.horizon; ++k) {
    ocp::Stage& st = qp.stages[k];
    st.resize_general(1);
    st.G(0, state_index::kX) = 1.0;
    st.g(0) = -1.0;
    st.soft(0) = 0.5;
  }
  auto solver = make_riccati_solver(tight_settings());
  ocp::OcpSolution sol;
  const SolveResult result = solver->solve(qp, nullptr, sol);
  ASSERT_EQ(result.status, SolveStatus::kSolved) << result.detail;
  expect_kkt(qp, sol, result);
  EXPECT_GT(sol.s[o.horizon](0), 0.1);
  // The slack carries the whole violation: row value = g exactly (active with mu = w).
  EXPECT_NEAR(sol.mu_g[o.horizon](0), 0.5, 1e-6);
}

TEST(Riccati, InputEqualityHoldsExactly) {
  for (int ne : {1, 2, 3}) {
    riccati_test::HoverOptions o;
    o.horizon = 15;
    o.halfplanes = ne < 3 ? 5 : 0;  // with the pitch torque held too, x cannot move
    ocp::OcpQp qp = riccati_test::hover_problem(o);
    for (int k = 0; k < o.horizon; ++k) {
      ocp::Stage& st = qp.stages[k];
      st.resize_equality(ne);
      st.E.row(0) << 1, -1, 1, -1;  // zero yaw torque
      if (ne > 1) st.E.row(1) << 1, 1, 1, 1;   // collective thrust deviation fixed
      if (ne > 2) st.E.row(2) << -1, 0, 1, 0;  // zero pitch torque
      st.e(0) = 0.0;
      if (ne > 1) st.e(1) = 0.05;
    }
    qp.terminal.active = false;
    auto solver = make_riccati_solver(tight_settings());
    ocp::OcpSolution sol;
    const SolveResult result = solver->solve(qp, nullptr, sol);
    ASSERT_EQ(result.status, SolveStatus::kSolved) << "ne = " << ne << ": " << result.detail;
    expect_kkt(qp, sol, result);
    for (int k = 0; k < o.horizon; ++k) {
      const ocp::Stage& st = qp.stages[k];
      EXPECT_LT((st.E * sol.u[k] - st.e).lpNorm<Eigen::Infinity>(), 1e-12) << "k = " << k;
    }
  }
}

TEST(Riccati, InfeasibleHardConstraintsAreReported) {
  riccati_test::HoverOptions o;
  o.halfplanes = 0;
  o.horizon = 20;
  ocp::OcpQp qp = riccati_test::hover_problem(o);
  for (int k = 5; k <= o.horizon; ++k) {
    ocp::Stage& st = qp.stages[k];
    st.resize_general(2);
    st.G(0, state_index::kX) = 1.0;  // x <= -1
    st.g(0) = -1.0;
    st.G(1, state_index::kX) = -1.0;  // x >= 1
    st.g(1) = -1.0;
  }
  auto solver = make_riccati_solver(tight_settings());
  ocp::OcpSolution sol;
  const SolveResult result = solver->solve(qp, nullptr, sol);
  EXPECT_EQ(result.status, SolveStatus::kInfeasible) << result.detail;
  EXPECT_EQ(sol.x.size(), static_cast<std::size_t>(o.horizon + 1));  // filled anyway

  // Input bounds that cannot meet an input equality.
  ocp::OcpQp qp2 = riccati_test::hover_problem(o);
  qp2.stages[3].resize_equality(1);
  qp2.stages[3].E.row(0) << 1, 1, 1, 1;
  qp2.stages[3].e(0) = 100.0;  // sum u = 100 with |u_i| <= 2
  const SolveResult result2 = solver->solve(qp2, nullptr, sol);
  EXPECT_EQ(result2.status, SolveStatus::kInfeasible) << result2.detail;
}

// ----------------------------------------------------------------------------------------
// Randomised property test: random feasible QPs of the whole structure.

TEST(Riccati, RandomFeasibleQpsHaveSmallResiduals) {
  auto solver = make_riccati_solver(tight_settings());
  int iterations = 0, worst = 0;
  constexpr int kProblems = 80;
  for (int seed = 0; seed < kProblems; ++seed) {
    const int N = 5 + seed % 26;
    const int ng = (seed * 7) % 9;
    const int ne = seed % 3;
    const ocp::OcpQp qp = riccati_test::random_problem(1000 + seed, N, ng, ne, seed % 2 == 1);
    ocp::OcpSolution sol;
    const SolveResult result = solver->solve(qp, nullptr, sol);
    ASSERT_EQ(result.status, SolveStatus::kSolved)
        << "seed " << seed << " (N " << N << ", ng " << ng << ", ne " << ne << "): " << result.detail;
    expect_kkt(qp, sol, result, 1e-6);
    iterations += result.iterations;
    worst = std::max(worst, result.iterations);
  }
  std::printf("  random QPs: mean %.1f, max %d iterations\n",
              static_cast<double>(iterations) / kProblems, worst);
}

// The workspace caches what depends only on A, B, E, Q, R (B T, the equality basis, A's
// nonzeros, diagonal weights) and leaves most per-row vectors unzeroed between solves: a solver
// reused across problems whose data, sizes and horizons all change must give exactly what a
// fresh solver gives, iteration for iteration.
TEST(Riccati, AReusedSolverGivesExactlyWhatAFreshOneGives) {
  auto reused = make_riccati_solver(tight_settings());
  for (int seed = 0; seed < 40; ++seed) {
    const int N = 5 + (seed * 11) % 21;
    const int ng = (seed * 5) % 7;
    const int ne = (seed / 2) % 3;
    const ocp::OcpQp qp = riccati_test::random_problem(5000 + seed, N, ng, ne, seed % 3 == 0);
    ocp::OcpSolution a, b;
    const SolveResult ra = reused->solve(qp, nullptr, a);
    const SolveResult rb = make_riccati_solver(tight_settings())->solve(qp, nullptr, b);
    ASSERT_EQ(ra.status, rb.status) << "seed " << seed;
    EXPECT_EQ(ra.iterations, rb.iterations) << "seed " << seed;
    for (int k = 0; k < N; ++k) {
      EXPECT_TRUE((a.u[k].array() == b.u[k].array()).all()) << "seed " << seed << ", u[" << k << "]";
    }
    for (int k = 0; k <= N; ++k) {
      EXPECT_TRUE((a.x[k].array() == b.x[k].array()).all()) << "seed " << seed << ", x[" << k << "]";
    }
  }
}

// ----------------------------------------------------------------------------------------
// Warm start, workspace growth, iteration limit, bad input.

/// The previous solution shifted by one stage (last stage repeated), as the MPC does.
ocp::OcpSolution shifted(const ocp::OcpSolution& s) {
  ocp::OcpSolution w = s;
  const int N = static_cast<int>(s.u.size());
  for (int k = 0; k < N; ++k) {
    w.x[k] = s.x[k + 1];
    w.u[k] = s.u[std::min(k + 1, N - 1)];
    w.pi[k] = s.pi[std::min(k + 1, N - 1)];
    w.mu_u_lb[k] = s.mu_u_lb[std::min(k + 1, N - 1)];
    w.mu_u_ub[k] = s.mu_u_ub[std::min(k + 1, N - 1)];
  }
  for (int k = 0; k < N; ++k) {
    if (w.s[k].size() == s.s[k + 1].size()) {
      w.s[k] = s.s[k + 1];
      w.mu_g[k] = s.mu_g[k + 1];
      w.mu_s[k] = s.mu_s[k + 1];
    }
    w.mu_x_lb[k] = s.mu_x_lb[k + 1];
    w.mu_x_ub[k] = s.mu_x_ub[k + 1];
  }
  return w;
}

TEST(Riccati, WarmStartFromShiftedSolution) {
  riccati_test::HoverOptions o;
  o.horizon = 30;
  ocp::OcpQp qp = riccati_test::hover_problem(o);
  for (bool duals : {false, true}) {
    RiccatiOptions options;
    options.warm_start_duals = duals;
    // At the test library's tolerance (1e-8) the answer is only fixed to about 1e-6 in u here
    // (a weakly active row: a cold solve ends 6.5e-7 from a 1e-11 solve), so warm and cold are
    // compared at 1e-10, where both are within 1e-8 of it.
    SolverSettings settings = tight_settings();
    settings.tolerance = 1e-10;
    auto solver = make_riccati_solver(settings, options);
    ocp::OcpSolution sol, sol_cold, sol_warm;
    ASSERT_TRUE(solver->solve(qp, nullptr, sol).ok());
    // Next MPC step: start from the predicted x_1.
    ocp::OcpQp next = qp;
    next.x0 = sol.x[1];
    const ocp::OcpSolution guess = shifted(sol);
    const SolveResult cold = solver->solve(next, nullptr, sol_cold);
    const SolveResult warm = solver->solve(next, &guess, sol_warm);
    ASSERT_TRUE(cold.ok()) << cold.detail;
    ASSERT_TRUE(warm.ok()) << warm.detail;
    expect_kkt(next, sol_warm, warm);
    EXPECT_LT((sol_warm.u[0] - sol_cold.u[0]).lpNorm<Eigen::Infinity>(), 1e-7);
    std::printf("  warm start (duals %d): cold %d iterations, warm %d iterations\n", duals,
                cold.iterations, warm.iterations);
  }
  // A warm start of the wrong size is ignored, not trusted.
  auto solver = make_riccati_solver(tight_settings());
  ocp::OcpSolution wrong, sol;
  wrong.x.resize(3);
  EXPECT_TRUE(solver->solve(qp, &wrong, sol).ok());
}

TEST(Riccati, WorkspaceFollowsTheHorizon) {
  auto solver = make_riccati_solver(tight_settings());
  for (int N : {10, 30, 12, 30, 10}) {
    riccati_test::HoverOptions o;
    o.horizon = N;
    const ocp::OcpQp qp = riccati_test::hover_problem(o);
    ocp::OcpSolution sol;
    const SolveResult result = solver->solve(qp, nullptr, sol);
    ASSERT_EQ(result.status, SolveStatus::kSolved) << "N = " << N << ": " << result.detail;
    expect_kkt(qp, sol, result);
  }
}

TEST(Riccati, IterationLimit) {
  SolverSettings s = tight_settings();
  s.max_iterations = 2;
  auto solver = make_riccati_solver(s);
  const ocp::OcpQp qp = riccati_test::hover_problem({});
  ocp::OcpSolution sol;
  const SolveResult result = solver->solve(qp, nullptr, sol);
  EXPECT_EQ(result.status, SolveStatus::kIterationLimit);
  EXPECT_EQ(result.iterations, 2);
  ASSERT_EQ(sol.u.size(), static_cast<std::size_t>(qp.horizon));
  EXPECT_TRUE(sol.u[0].allFinite());
}

TEST(Riccati, GarbageIsAnInvalidProblemNotACrash) {
  auto solver = make_riccati_solver(tight_settings());
  const ocp::OcpQp good = riccati_test::hover_problem({});
  ocp::OcpSolution sol;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  ocp::OcpQp qp = good;
  qp.stages[3].A(2, 2) = nan;
  EXPECT_EQ(solver->solve(qp, nullptr, sol).error, SolveError::kInvalidProblem);
  qp = good;
  qp.x0(0) = nan;
  EXPECT_EQ(solver->solve(qp, nullptr, sol).error, SolveError::kInvalidProblem);
  qp = good;
  qp.stages[5].g(0) = nan;
  EXPECT_EQ(solver->solve(qp, nullptr, sol).error, SolveError::kInvalidProblem);
  qp = good;
  qp.terminal.level = nan;
  EXPECT_EQ(solver->solve(qp, nullptr, sol).error, SolveError::kInvalidProblem);
  qp = good;
  qp.stages.resize(4);  // fewer stages than N + 1
  const SolveResult r = solver->solve(qp, nullptr, sol);
  EXPECT_EQ(r.error, SolveError::kInvalidProblem);
  EXPECT_EQ(r.status, SolveStatus::kNumericalError);  // the default: nothing was solved
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.detail.empty());
  // The solver is still usable afterwards.
  EXPECT_TRUE(solver->solve(good, nullptr, sol).ok());
}

TEST(Riccati, DataEqualToTheCachedPartsIsStillValidatedWhenItChanges) {
  // The solver skips re-checking Q, R, A, B, E that are bitwise those of its last solve: any
  // change to them (here after a successful solve filled that cache) must be checked in full,
  // with the message a fresh validation gives.
  auto solver = make_riccati_solver(tight_settings());
  ocp::OcpQp good = riccati_test::hover_problem({});
  for (int k = 0; k < good.horizon; ++k) {  // the yaw-torque equality: E is cached too
    good.stages[k].resize_equality(1);
    good.stages[k].E << 1, -1, 1, -1;
    good.stages[k].e << 0.0;
  }
  ocp::OcpSolution sol;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::function<void(ocp::OcpQp&)>> breaks = {
      [&](ocp::OcpQp& qp) { qp.stages[2].A(1, 4) = nan; },
      [&](ocp::OcpQp& qp) { qp.stages[2].B(5, 0) = inf; },
      [&](ocp::OcpQp& qp) { qp.stages[2].E(0, 1) = nan; },
      [&](ocp::OcpQp& qp) { qp.stages[4].Q(3, 3) = nan; },
      [&](ocp::OcpQp& qp) { qp.stages[4].Q(0, 1) += 1.0; },
      [&](ocp::OcpQp& qp) { qp.stages[good.horizon].Q(2, 7) -= 1.0; },
      [&](ocp::OcpQp& qp) { qp.stages[1].R(2, 2) = -inf; },
      [&](ocp::OcpQp& qp) { qp.stages[1].R(3, 0) = 0.5; },
  };
  for (std::size_t i = 0; i < breaks.size(); ++i) {
    ASSERT_TRUE(solver->solve(good, nullptr, sol).ok()) << i;
    ocp::OcpQp bad = good;
    breaks[i](bad);
    const std::string expected = ocp::validate(bad);
    ASSERT_FALSE(expected.empty()) << i;
    const SolveResult r = solver->solve(bad, nullptr, sol);
    EXPECT_EQ(r.error, SolveError::kInvalidProblem) << i;
    EXPECT_EQ(r.detail, expected) << i;
  }
}

TEST(Riccati, IndefiniteDataIsANumericalError) {
  auto solver = make_riccati_solver(tight_settings());
  ocp::OcpQp qp = riccati_test::hover_problem({});
  qp.stages[4].R = -InputWeightMatrix::Identity();  // symmetric, passes validate, not PD
  ocp::OcpSolution sol;
  EXPECT_EQ(solver->solve(qp, nullptr, sol).status, SolveStatus::kNumericalError);
  // Rank-deficient input equalities (two equal rows).
  qp = riccati_test::hover_problem({});
  qp.stages[2].resize_equality(2);
  qp.stages[2].E.row(0) << 1, -1, 1, -1;
  qp.stages[2].E.row(1) << 1, -1, 1, -1;
  const SolveResult r = solver->solve(qp, nullptr, sol);
  EXPECT_EQ(r.status, SolveStatus::kNumericalError) << r.detail;
}

// ----------------------------------------------------------------------------------------
// Warm starts that do not fit the new problem (issue "The solver's worst case").

TEST(RiccatiWarmStart, AStartThatDoesNotFitIsDroppedForTheColdStart) {
  // The paper forest at N = 100: the halfplanes of far stages move from step to step, and some
  // shifted plans violate them (in the first 8 s: steps 2, 5, 10, 11, 12 and 20 more). Each warm
  // solve either keeps the start (the same solve as with warm_restart_mu = 0, to the bit) or
  // drops it before any Newton step (the cold solve); dropping must happen, and
  // where it does the kept start would have cost more iterations than the cold one.
  Scenario s = load_scenario_file(std::string(QUADMPC_SOURCE_DIR) + "/scenarios/paper.yaml", {});
  s.controller.stage1_horizon = s.controller.stage2_horizon = 100;
  s.duration = 8.0;
  const auto qps = sim::record_qps(s, sim::design_controller<kPaperStates>(s), 1000);
  // The interior point method's own warm start is under test: the active-set shortcut (which
  // solves most of these QPs without it) is off.
  RiccatiOptions ipm;
  ipm.active_set_shortcut = false;
  RiccatiOptions keep = ipm;
  keep.warm_restart_mu = 0.0;
  auto solver = make_riccati_solver(SolverSettings{}, ipm);
  auto keeping = make_riccati_solver(SolverSettings{}, keep);
  // Equal plans: to the bit for a kept start; a dropped one replays the cold path after its own
  // residual pass, which leaves the cold solve's rounding (measured within 4e-14 in u).
  const auto same = [](const ocp::OcpSolution& a, const ocp::OcpSolution& b, double tol) {
    for (std::size_t k = 0; k < a.u.size(); ++k)
      if ((a.u[k] - b.u[k]).lpNorm<Eigen::Infinity>() > tol) return false;
    return true;
  };
  int dropped = 0, kept_total = 0, cold_total = 0;
  ocp::OcpSolution warm_sol, kept_sol, cold_sol;
  for (const auto& rec : qps) {
    if (!rec.warm_start) continue;
    const SolveResult warm = solver->solve(rec.qp, &*rec.warm_start, warm_sol);
    const SolveResult kept = keeping->solve(rec.qp, &*rec.warm_start, kept_sol);
    const SolveResult cold = solver->solve(rec.qp, nullptr, cold_sol);
    ASSERT_TRUE(warm.ok() && kept.ok() && cold.ok()) << "step " << rec.step;
    const bool is_kept = warm.iterations == kept.iterations && same(warm_sol, kept_sol, 0.0);
    const bool is_cold = warm.iterations == cold.iterations && same(warm_sol, cold_sol, 1e-12);
    EXPECT_TRUE(is_kept || is_cold) << "step " << rec.step << ": warm " << warm.iterations << " iterations, kept "
                                    << kept.iterations << ", cold " << cold.iterations;
    if (is_cold && !is_kept) {
      ++dropped;
      kept_total += kept.iterations;
      cold_total += cold.iterations;
    }
  }
  EXPECT_GE(dropped, 3);
  EXPECT_GT(kept_total, cold_total);
  std::printf("  paper forest, N = 100, 80 steps: %d warm starts dropped; kept they would take %d iterations, "
              "cold took %d\n", dropped, kept_total, cold_total);
}

TEST(RiccatiWarmStart, NoisyStageTwoNeedsFewIterations) {
  // The shipped noisy climb: sensor noise moves x_0 and the terminal set's centre every step.
  // Warm-started as in the loop, the stage-2 QPs took a median of 15 iterations when the
  // terminal slack was floored at the shifted plan's x_N (outside the set), 3 now.
  const Scenario s = load_scenario_file(std::string(QUADMPC_SOURCE_DIR) + "/scenarios/noisy_climb.yaml", {});
  const auto qps = sim::record_qps(s, sim::design_controller<kPaperStates>(s), 1000);
  RiccatiOptions ipm;  // the interior point method's warm start (no active-set shortcut)
  ipm.active_set_shortcut = false;
  auto solver = make_riccati_solver(SolverSettings{}, ipm);
  std::vector<double> its;
  ocp::OcpSolution sol;
  for (const auto& rec : qps) {
    if (rec.stage != 2 || !rec.warm_start || !rec.qp.terminal.active) continue;
    const SolveResult r = solver->solve(rec.qp, &*rec.warm_start, sol);
    ASSERT_TRUE(r.ok()) << "step " << rec.step << ": " << r.detail;
    its.push_back(r.iterations);
  }
  ASSERT_GE(its.size(), 100u);
  std::sort(its.begin(), its.end());
  const double median = its[its.size() / 2];
  EXPECT_LE(median, 4.0);
  std::printf("  noisy climb: %zu warm stage-2 QPs, median %.0f iterations, max %.0f\n", its.size(), median,
              its.back());
}

// ----------------------------------------------------------------------------------------
// The active-set shortcut (src/solvers/riccati/shortcut.cpp): the QP solved as the LQ problem
// it is when only the terminal ellipsoid can be active, checked against the interior point
// method alone on the same QPs.

RiccatiOptions ipm_only() {
  RiccatiOptions o;
  o.active_set_shortcut = false;
  return o;
}

/// Largest |u_a - u_b| over the plan.
double plan_gap(const ocp::OcpSolution& a, const ocp::OcpSolution& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.u.size(); ++k) d = std::max(d, (a.u[k] - b.u[k]).lpNorm<Eigen::Infinity>());
  return d;
}

bool by_shortcut(const SolveResult& r) { return r.ok() && r.iterations == 0 && r.detail == "active set"; }

TEST(RiccatiShortcut, EqualsTheInteriorPointAnswerOnTheLoopsQps) {
  // Every QP of three shipped scenarios (noisy stage 2 with the terminal set active at nearly
  // every step, the paper forest, the noisy climb), solved in the loop's order and warm start by
  // the default solver and by the interior point method alone: where the shortcut answers, the
  // plan and the terminal multiplier are the IPM's within its tolerance (the objective at most its), the KKT
  // check passes, and with mu > 0 x_N lies on the ellipsoid.
  for (const char* name : {"random_forest", "paper", "noisy_climb"}) {
    const Scenario s = load_scenario_file(std::string(QUADMPC_SOURCE_DIR) + "/scenarios/" + name + ".yaml", {});
    const auto qps = sim::record_qps(s, sim::design_controller<kPaperStates>(s), 100000);
    auto fast = make_riccati_solver(SolverSettings{});
    auto slow = make_riccati_solver(SolverSettings{}, ipm_only());
    int shortcuts = 0, on_boundary = 0;
    double worst_gap = 0.0;
    ocp::OcpSolution a, b;
    for (const auto& rec : qps) {
      const ocp::OcpSolution* ws = rec.warm_start ? &*rec.warm_start : nullptr;
      const SolveResult ra = fast->solve(rec.qp, ws, a);
      const SolveResult rb = slow->solve(rec.qp, ws, b);
      ASSERT_TRUE(ra.ok() && rb.ok()) << name << " step " << rec.step << ": " << ra.detail << " / " << rb.detail;
      if (!by_shortcut(ra)) continue;
      ++shortcuts;
      expect_kkt(rec.qp, a, ra);
      const double gap = plan_gap(a, b);
      worst_gap = std::max(worst_gap, gap);
      EXPECT_LE(gap, 1e-6) << name << " step " << rec.step;
      // Where x_N ends just inside the set, the IPM's multiplier is its barrier's (up to 3e-4
      // here) and the exact one 0; where the set is active both are 5 to 30.
      EXPECT_NEAR(a.mu_terminal, b.mu_terminal, 1e-3 * (1.0 + b.mu_terminal)) << name << " step " << rec.step;
      // The IPM's answer keeps its soft rows' slacks in the interior (s ~ mu / lam_s, each
      // penalised by w): its objective is above the exact one by that much (3.6e-5 in the
      // random forest's stage 1), and below it only by what its primal tolerance allows.
      const double obj_scale = 1.0 + std::abs(rb.objective);
      EXPECT_LE(ra.objective, rb.objective + 1e-9 * obj_scale) << name << " step " << rec.step;
      EXPECT_GE(ra.objective, rb.objective - 1e-5 * obj_scale) << name << " step " << rec.step;
      if (rec.qp.terminal.active && a.mu_terminal > 0.0) {
        ++on_boundary;
        const StateVector e = a.x.back() - rec.qp.terminal.center;
        EXPECT_NEAR(e.dot(rec.qp.terminal.P * e), rec.qp.terminal.level, 1e-9 * rec.qp.terminal.level);
      }
    }
    // Most of these QPs have no active inequality but the terminal one.
    EXPECT_GE(shortcuts, static_cast<int>(qps.size()) / 2) << name;
    if (std::string(name) != "paper") {
      EXPECT_GE(on_boundary, 10) << name;
    }
    std::printf("  %s: %d of %zu QPs by the shortcut (%d with the terminal set active), largest plan gap "
                "to the IPM %.1e N\n", name, shortcuts, qps.size(), on_boundary, worst_gap);
  }
}

TEST(RiccatiShortcut, DeclinesWhenAnotherInequalityIsActiveAndTheIpmAnswersAsAlone) {
  // Obstacle 0 sits beside the straight line: its halfplanes are active. The shortcut's LQ
  // optimum violates them, so the interior point method solves the QP, to the bit as it does
  // with the shortcut off (the attempt runs in a workspace of its own).
  for (const bool soft : {false, true}) {
    riccati_test::HoverOptions o;
    o.soft = soft;
    const ocp::OcpQp qp = riccati_test::hover_problem(o);
    auto fast = make_riccati_solver(tight_settings());
    auto slow = make_riccati_solver(tight_settings(), ipm_only());
    ocp::OcpSolution a, b;
    const SolveResult ra = fast->solve(qp, nullptr, a);
    const SolveResult rb = slow->solve(qp, nullptr, b);
    ASSERT_TRUE(ra.ok() && rb.ok());
    EXPECT_GT(ra.iterations, 0);
    EXPECT_EQ(ra.iterations, rb.iterations);
    EXPECT_EQ(plan_gap(a, b), 0.0);
    double mu_g = 0.0;
    for (const auto& m : a.mu_g) mu_g = std::max(mu_g, m.size() ? m.maxCoeff() : 0.0);
    EXPECT_GT(mu_g, 1e-3) << "a halfplane is active";
  }
}

TEST(RiccatiShortcut, FollowsChangedDataAndTheTerminalMultiplier) {
  // One solver over a sequence of QPs: the terminal set inactive, then active (a far target),
  // then the weights, the ellipsoid's P and the horizon changed. Each answer by the shortcut
  // must equal a fresh interior point solve of that QP (a stale factorisation would not).
  riccati_test::HoverOptions o;
  o.halfplanes = 0;
  o.input_bounds = false;
  o.tilt_bounds = false;
  auto fast = make_riccati_solver(tight_settings());
  int answered = 0, with_mu = 0;
  const auto check = [&](const ocp::OcpQp& qp, const char* what) {
    auto slow = make_riccati_solver(tight_settings(), ipm_only());
    ocp::OcpSolution a, b;
    const SolveResult ra = fast->solve(qp, nullptr, a);
    const SolveResult rb = slow->solve(qp, nullptr, b);
    ASSERT_TRUE(ra.ok() && rb.ok()) << what;
    EXPECT_TRUE(by_shortcut(ra)) << what << ": " << ra.iterations << " iterations";
    answered += by_shortcut(ra);
    with_mu += a.mu_terminal > 1e-6;
    expect_kkt(qp, a, ra);
    EXPECT_LE(plan_gap(a, b), 1e-6) << what;
    EXPECT_NEAR(a.mu_terminal, b.mu_terminal, 1e-5 * (1.0 + b.mu_terminal)) << what;
  };
  ocp::OcpQp qp = riccati_test::hover_problem(o);
  qp.terminal.level = 1e6;  // inactive
  check(qp, "terminal set inactive");
  qp.terminal.level = 0.01;  // the target is out of reach of the unconstrained plan: active
  check(qp, "terminal set active");
  for (auto& st : qp.stages) st.R *= 3.0;
  check(qp, "weights changed");
  qp.terminal.P *= 2.0;
  check(qp, "P changed");
  o.horizon = 20;
  ocp::OcpQp shorter = riccati_test::hover_problem(o);
  check(shorter, "horizon changed");
  EXPECT_EQ(answered, 5);
  EXPECT_GE(with_mu, 3);
}

TEST(RiccatiShortcut, DeclinesATerminalSetTheLqProblemCannotReach) {
  // x0 5 m from the target at N = 1: x_N cannot reach the small ellipsoid, the scalar
  // equation has no root (the four inputs move x_N in four of ten directions), so the IPM
  // answers: infeasible.
  riccati_test::HoverOptions o;
  o.horizon = 1;
  o.halfplanes = 0;
  o.input_bounds = false;
  o.tilt_bounds = false;
  ocp::OcpQp qp = riccati_test::hover_problem(o);
  qp.x0(state_index::kX) = 5.0;  // [m] from a target 1e-3 m away, in one 0.05 s step
  auto fast = make_riccati_solver(tight_settings());
  ocp::OcpSolution a;
  const SolveResult ra = fast->solve(qp, nullptr, a);
  EXPECT_FALSE(by_shortcut(ra));
  EXPECT_NE(ra.status, SolveStatus::kSolved);
}

}  // namespace
}  // namespace quadmpc::solvers
