#pragma once
// Structure-exploiting QP backend "riccati": a primal-dual interior point method (Mehrotra
// predictor-corrector) whose Newton step is one Riccati recursion over the horizon (cost
// linear in N), in the spirit of HPIPM (Frison & Diehl, "HPIPM: a high-performance quadratic
// programming framework for model predictive control", IFAC 2020).
//
// Handles every part of ocp::OcpQp: state and input bounds, hard and soft (exact L1) general
// rows, per-stage input equalities (eliminated exactly inside the stage's Riccati step) and
// the quadratic terminal constraint (one scalar inequality of the same IPM). The workspace is
// sized to the largest horizon seen; solve() does not allocate after the first call at a size.
//
// Termination (settings.tolerance = tol): stationarity <= tol * max(1, |q|, |r|, largest
// multiplier); primal residuals <= tol * max(1, |x0|, |b|, |g|, |e|, finite bounds, level);
// largest lam * slack <= tol * max(1, |q|, |r|, mean inequality multiplier). Multipliers beyond
// divergence_threshold, a blocked step or a row violated by x0 give kInfeasible. Known limit:
// the condensed (not square-root) Riccati factorisation loses accuracy once lam / slack passes
// ~1e12; tolerances below ~1e-8 can then end in kIterationLimit with the best iterate.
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
  double fraction_to_boundary = 0.995;  ///< step = min(1, tau * max step to the boundary)
  double initial_slack = 1.0;           ///< cold start: constraint slacks floored at this
  /// Warm start: slacks floored at warm_slack, multipliers warm_mu / slack. Measured on 100 QPs
  /// recorded from the paper forest at N = 30 (warm start = the loop's shifted plan): mean
  /// iterations 3.15 with (1e-2, 1e-2), 2.43 with (1e-4, 1e-3); see `quadmpc bench`.
  double warm_slack = 1e-4;
  double initial_mu = 1.0;              ///< cold start: multipliers = initial_mu / slack
  double warm_mu = 1e-3;
  /// Multipliers beyond divergence_threshold * (1 + gradient scale) with the primal residual
  /// still unconverged are read as infeasibility (diverging dual = Farkas certificate).
  double divergence_threshold = 1e8;
};

/// The riccati backend (see the file comment).
std::unique_ptr<QpSolver> make_riccati_solver(const SolverSettings& settings);
std::unique_ptr<QpSolver> make_riccati_solver(const SolverSettings& settings,
                                              const RiccatiOptions& options);

}  // namespace quadmpc::solvers
