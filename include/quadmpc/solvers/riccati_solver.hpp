#pragma once
// Structure-exploiting QP backend "riccati": a primal-dual interior point method (Mehrotra
// predictor-corrector) whose Newton step is one Riccati recursion over the horizon (cost
// linear in N), in the spirit of HPIPM (Frison & Diehl, "HPIPM: a high-performance quadratic
// programming framework for model predictive control", IFAC 2020).
//
// Handles every part of ocp::OcpQp: state and input bounds, hard and soft (exact L1) general
// rows, per-stage input equalities (eliminated exactly: the inputs are written in a basis of
// null(E) and range(E'), and the range part is fixed by E u = e) and
// the quadratic terminal constraint (one scalar inequality of the same IPM). The workspace is
// sized to the largest horizon seen; solve() does not allocate after the first call at a size.
//
// Termination (settings.tolerance = tol): stationarity <= tol * max(1, |q|, |r|, largest
// multiplier); primal residuals <= tol * max(1, |x0|, |b|, |g|, |e|, finite bounds, level);
// largest lam * slack <= tol * max(1, |q|, |r|, mean inequality multiplier). Multipliers beyond
// divergence_threshold, a blocked step or a row violated by x0 give kInfeasible. The Newton
// step's Riccati recursion is the square-root form (Cholesky factors of each stage's Hessian,
// so every cost-to-go is PSD by construction even when lam / slack reaches 1e16).
#include <memory>

#include "quadmpc/solvers/qp_solver.hpp"

namespace quadmpc::solvers {

/// Algorithm knobs beyond the common SolverSettings (defaults are the tested ones).
struct RiccatiOptions {
  /// With a warm start: take its multipliers too (floored into the interior), not only its
  /// primal. Measured on the shifted hover problem at N = 30: cold 7, primal-only 6, with
  /// duals 5 iterations. Off by default (a stale active set's multipliers can also mislead).
  bool warm_start_duals = false;
  /// Cold start from the unconstrained LQ optimum (costs one Riccati pass); otherwise from a
  /// rollout of the smallest admissible inputs.
  bool cold_start_lqr = true;
  /// tau_min: a corrector step is min(1, tau_min * max step to the boundary); an affine step
  /// taken without a corrector (it already lands within the tolerance) uses Ipopt's
  /// tau = max(tau_min, 1 - mu).
  double fraction_to_boundary = 0.995;
  double initial_slack = 1.0;           ///< cold start: constraint slacks floored at this
  double initial_mu = 1.0;              ///< cold start: multipliers = initial_mu / slack
  /// Warm start: slacks floored at warm_slack, multipliers warm_mu / slack (so a constraint the
  /// warm start holds active starts with multiplier warm_mu / warm_slack = 1e3, one the warm
  /// start leaves slack near zero). Measured on the 100 QPs `quadmpc bench` records from the
  /// paper forest (warm start = the loop's shifted plan), mean iterations at N = 30 / N = 10:
  /// 3.15 / 3.20 with (1e-2, 1e-2), 2.43 / 2.89 with (1e-4, 1e-3), 1.38 / 1.54 with
  /// (1e-8, 1e-5); (1e-12, 1e-5) left 2 and 4 of them unsolved.
  double warm_slack = 1e-8;
  double warm_mu = 1e-5;
  /// A warm start whose mean complementarity exceeds warm_restart_mu * warm_mu is dropped for
  /// the cold start before the first Newton step (0: never). Over every QP of four shipped
  /// scenarios (paper, paper_wind_noise, random_forest, gusty_forest) at N = 30 and 100 and of the
  /// noisy climb, every warm start that fit had a mean of warm_mu (1e-5) and every one above 1e-4
  /// needed 11 to 18 iterations (cold: 5 to 7).
  double warm_restart_mu = 10.0;
  /// Before the interior point iterations, try the QP as the LQ problem it is when no
  /// inequality is active but the terminal ellipsoid (two Riccati vector passes on a cached
  /// factorisation and a scalar equation for the terminal multiplier), kept only when every
  /// inequality holds and the convergence test passes (iterations 0, detail "active set";
  /// src/solvers/riccati/shortcut.cpp). Tried when the previous answer had no other active
  /// inequality.
  bool active_set_shortcut = true;
  /// Multipliers beyond divergence_threshold * (1 + gradient scale) with the primal residual
  /// still unconverged are read as infeasibility (diverging dual = Farkas certificate).
  double divergence_threshold = 1e8;
};

/// The riccati backend (see the file comment) for the model with NX states (the method is
/// compiled once per model size, src/solvers/riccati/settings.hpp).
template <int NX>
std::unique_ptr<BasicQpSolver<NX>> make_riccati_solver(const SolverSettings& settings,
                                                       const RiccatiOptions& options);
/// The paper model's.
std::unique_ptr<QpSolver> make_riccati_solver(const SolverSettings& settings);
std::unique_ptr<QpSolver> make_riccati_solver(const SolverSettings& settings,
                                              const RiccatiOptions& options);

}  // namespace quadmpc::solvers
