// Timing of the riccati backend (not a test, not wired into CMake). Median wall time of many
// solves of the hover problem (5 halfplanes per stage, tilt and input bounds, terminal set
// active) at N = 10 and N = 30, cold and warm (shifted solution), against one textbook
// unconstrained Riccati solve of the same size and against Ipopt.
//
// Build (after building quadmpc_solvers in build-riccati):
//   g++ -O3 -DNDEBUG -std=c++20 -I include -I tests -I /usr/include/eigen3 \
//       bench/riccati_bench.cpp build-riccati/libquadmpc_solvers.a build-riccati/libquadmpc_ocp.a \
//       $(pkg-config --libs ipopt) -o /tmp/riccati_bench
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <Eigen/Cholesky>

#include "quadmpc/solvers/qp_solver.hpp"
#include "quadmpc/solvers/riccati_solver.hpp"
#include "solvers/test_riccati_problems.hpp"

using namespace quadmpc;
using Clock = std::chrono::steady_clock;

template <typename F>
double median_us(int reps, F&& f) {
  std::vector<double> t(reps);
  for (int i = 0; i < reps; ++i) {
    const auto a = Clock::now();
    f();
    t[i] = std::chrono::duration<double, std::micro>(Clock::now() - a).count();
  }
  std::nth_element(t.begin(), t.begin() + reps / 2, t.end());
  return t[reps / 2];
}

/// One unconstrained finite-horizon Riccati solve (backward pass, gains, rollout).
double lqr_solve(const ocp::OcpQp& qp, std::vector<GainMatrix>& K, std::vector<StateMatrix>& P) {
  const int N = qp.horizon;
  P[N] = qp.stages[N].Q;
  for (int k = N - 1; k >= 0; --k) {
    const ocp::Stage& st = qp.stages[k];
    const Eigen::Matrix<double, kInputs, kStates> BP = st.B.transpose() * P[k + 1];
    const InputWeightMatrix H = st.R + BP * st.B;
    K[k] = H.llt().solve(BP * st.A);
    P[k] = st.Q + st.A.transpose() * P[k + 1] * st.A - (BP * st.A).transpose() * K[k];
  }
  StateVector x = qp.x0;
  double sum = 0.0;
  for (int k = 0; k < N; ++k) {
    const InputVector u = -K[k] * x;
    x = qp.stages[k].A * x + qp.stages[k].B * u;
    sum += u(0);
  }
  return sum;
}

int main() {
  solvers::SolverSettings settings;  // tolerance 1e-8, the default
  for (int N : {10, 30}) {
    riccati_test::HoverOptions o;
    o.horizon = N;
    o.halfplanes = 5;
    const ocp::OcpQp qp = riccati_test::hover_problem(o);
    auto solver = solvers::make_riccati_solver(settings);
    ocp::OcpSolution sol, warm_sol;
    const solvers::SolveResult first = solver->solve(qp, nullptr, sol);
    ocp::OcpQp next = qp;
    next.x0 = sol.x[1];
    ocp::OcpSolution guess = sol;  // shifted by one stage
    for (int k = 0; k < N; ++k) {
      guess.x[k] = sol.x[k + 1];
      guess.u[k] = sol.u[std::min(k + 1, N - 1)];
    }
    for (int k = 0; k < N; ++k) guess.s[k] = sol.s[k + 1].size() == guess.s[k].size() ? sol.s[k + 1] : guess.s[k];
    solvers::SolveResult cold, warm;
    const double t_cold = median_us(2000, [&] { cold = solver->solve(next, nullptr, sol); });
    const double t_warm = median_us(2000, [&] { warm = solver->solve(next, &guess, warm_sol); });
    std::vector<GainMatrix> K(N);
    std::vector<StateMatrix> P(N + 1);
    volatile double sink = 0.0;
    const double t_lqr = median_us(20000, [&] { sink = sink + lqr_solve(qp, K, P); });
    auto ipopt = solvers::make_solver(SolverKind::kIpopt, settings);
    ocp::OcpSolution isol, iwarm;
    solvers::SolveResult icold, iw;
    const double t_ipopt_cold = median_us(20, [&] { icold = ipopt->solve(next, nullptr, isol); });
    const double t_ipopt_warm = median_us(20, [&] { iw = ipopt->solve(next, &guess, iwarm); });
    int active_rows = 0;
    for (int k = 0; k <= N; ++k)
      for (int i = 0; i < next.stages[k].num_general(); ++i) active_rows += sol.mu_g[k](i) > 1e-6;
    std::printf("N = %2d (first solve %s, %d it; %d active halfplanes, mu_terminal %.3g)\n", N,
                std::string(solvers::to_string(first.status)).c_str(), first.iterations,
                active_rows, sol.mu_terminal);
    std::printf("  riccati cold %8.1f us (%2d it, %s)  warm %8.1f us (%2d it, %s)\n", t_cold,
                cold.iterations, std::string(solvers::to_string(cold.status)).c_str(), t_warm,
                warm.iterations, std::string(solvers::to_string(warm.status)).c_str());
    std::printf("  one unconstrained Riccati solve %6.2f us  -> cold = %.0fx, warm = %.0fx\n", t_lqr,
                t_cold / t_lqr, t_warm / t_lqr);
    std::printf("  ipopt cold %8.1f us (%d it)  warm %8.1f us (%d it)  -> speed-up cold %.0fx, warm %.0fx\n",
                t_ipopt_cold, icold.iterations, t_ipopt_warm, iw.iterations, t_ipopt_cold / t_cold,
                t_ipopt_warm / t_warm);
  }
}
