// The riccati backend's interior point loop (see ipm.hpp and riccati_solver.hpp).
//
// Every inequality is written as c(z) + t = 0 with a slack t >= 0 and a multiplier lam >= 0
// (infeasible start: c(z) + t = r need not be zero before convergence). A Newton step of the
// perturbed KKT system, lam * t = sigma * mu, eliminates dt and dlam row by row:
//   dlam = (lam / t) * dc + beta,   beta = (lam * r - r_c) / t,   r_c = lam * t + corr - sigma mu,
// which adds (lam / t) a a' to the Hessian and a * (lam + beta) to the gradient of the stage
// that row a belongs to. A soft row also carries its slack s >= 0 (multiplier lam_s) and the
// stationarity w - lam - lam_s = 0; s is eliminated per row, giving the effective weight
// 1 / (t / lam + s / lam_s). The terminal ellipsoid adds 2 lam_T P (Hessian of the Lagrangian)
// plus (lam_T / t_T) grad grad'. What is left is an equality-constrained LQ problem in
// (dx, du), solved by one square-root Riccati recursion (see factorize) whose dynamics
// multipliers are the new pi and whose per-stage input equalities are eliminated exactly (the
#include "solvers/riccati/ipm.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {

bool RiccatiIpm::within_tolerance(double stationarity, double primal, double complementarity,
                                  double scale_comp) const {
  const double tol = settings_.tolerance;
  return stationarity <= tol * scale_iter_ && primal <= tol * scale_primal_ &&
         complementarity <= tol * scale_comp;
}

bool RiccatiIpm::kkt_within_tolerance(const ocp::KktResiduals& kkt, double scale_comp) const {
  return kkt.dual <= settings_.tolerance * scale_iter_ &&
         within_tolerance(kkt.stationarity, kkt.primal, kkt.complementarity, scale_comp);
}

SolveResult RiccatiIpm::solve(const OcpQp& qp, const OcpSolution* warm_start,
                              OcpSolution& solution) {
  const auto t_start = std::chrono::steady_clock::now();
  SolveResult result;
  // The best iterate so far is written to `solution` only when the loop is about to leave it
  // (or returns): pending_best says the current iterate is the best and not yet written. A
  // one-step solve then writes its answer once.
  bool pending_best = false;
  const auto flush_best = [&] {
    if (pending_best) write_solution(qp, solution);
    pending_best = false;
  };
  // known: the KKT residuals of `solution` when they have just been computed.
  // by_shortcut: the answer of the active-set shortcut (no multiplier but the terminal one).
  const auto finish = [&](SolveStatus status, const char* detail,
                          const ocp::KktResiduals* known = nullptr, bool by_shortcut = false) {
    flush_best();
    result.status = status;
    result.detail = detail;
    result.residuals = known != nullptr ? *known : ocp::kkt_residuals(qp, solution);
    result.objective = ocp::objective(qp, solution);
    // The next QP tries the shortcut when this answer's active set is the shortcut's.
    if (options_.active_set_shortcut) {
      shortcut_hint_ = by_shortcut || (status == SolveStatus::kSolved &&
                                       only_terminal_active(solution, 1e-6 * std::max(1.0, scale_dual_)));
    }
    result.solve_time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start)
            .count();
    return result;
  };

  // The active-set shortcut (shortcut.cpp) is tried when the last answer had no active
  // inequality but the terminal one; it runs in a workspace of its own.
  const bool try_shortcut = options_.active_set_shortcut && shortcut_hint_;
  // Stages whose Q, R (A, B, E) are bitwise the cached ones were validated with them: validate
  // skips their finiteness and symmetry checks and load_data their analysis. The cache is the
  // shortcut's when it is tried (this workspace is loaded only by the solves that iterate).
  RiccatiIpm& cache = try_shortcut ? shortcut() : *this;
  cache.compare_cached(qp);
  const std::string problem = ocp::validate(qp, cache.checked_);
  if (!problem.empty()) {
    result.error = SolveError::kInvalidProblem;
    result.detail = problem;
    if (qp.horizon >= 0 && static_cast<int>(qp.stages.size()) >= qp.horizon + 1) {
      solution.resize_like(qp);
    }
    result.solve_time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start)
            .count();
    return result;
  }
  if (try_shortcut) {
    ocp::KktResiduals kkt;
    if (shortcut_->solve_lq_shortcut(qp, solution, kkt)) {
      result.iterations = 0;
      return finish(SolveStatus::kSolved, "active set", &kkt, true);  // short: no heap string
    }
    compare_cached(qp);  // this workspace's own flags, for load_data
  }
  load_data(qp);
  if (!equality_rank_ok_) {
    // No factorisation with a rank-deficient E (its null-space basis is incomplete): the
    // reported iterate is the rollout of the smallest admissible inputs.
    initialize(qp, nullptr, /*allow_lqr=*/false);
    compute_residuals(qp);
    write_solution(qp, solution);
    return finish(SolveStatus::kNumericalError, "E rank-deficient");
  }
  bool use_warm =
      settings_.warm_start && warm_start != nullptr && warm_start_matches(qp, *warm_start);
  initialize(qp, use_warm ? warm_start : nullptr, /*allow_lqr=*/true);
  // A hard row at k = 0 without input terms only tests the fixed x0.
  {
    const Stage& st = qp.stages[0];
    for (int i = 0; i < st.num_general(); ++i) {
      if (st.soft(i) > 0.0 || !st.D.row(i).isZero()) continue;
      if (st.G.row(i).dot(qp.x0) - st.g(i) > settings_.tolerance * scale_primal_) {
        compute_residuals(qp);
        write_solution(qp, solution);
        return finish(SolveStatus::kInfeasible, "x0 violates a row");
      }
    }
  }

  const double tol = settings_.tolerance;
  const double divergence = options_.divergence_threshold * (1.0 + scale_dual_);
  int stalled = 0, best_iteration = -1;
  double best_merit = std::numeric_limits<double>::infinity();
  for (int it = 0;; ++it) {
    result.iterations = it;
    Norms n = compute_residuals(qp);
    // A warm start whose mean complementarity is far above the warm_mu it was built on does not
    // fit this problem (rows the shifted plan violates: new halfplanes along a long horizon).
    // Such starts needed 11 to 18 iterations where the cold start needs 5 to 7, and no start
    // that fits took more than 1e-5 (docs/speed.md): restart cold, before any Newton step.
    if (it == 0 && use_warm && options_.warm_restart_mu > 0.0 && num_inequalities_ > 0 &&
        n.mu > options_.warm_restart_mu * options_.warm_mu) {
      use_warm = false;
      initialize(qp, nullptr, /*allow_lqr=*/true);
      n = compute_residuals(qp);
    }
    if (!std::isfinite(n.stationarity + n.primal + n.complementarity + n.lam_max)) {
      if (best_iteration < 0) write_solution(qp, solution);
      return finish(SolveStatus::kNumericalError, "NaN in iterate");
    }
    // Dual residuals are relative to the cost gradients and the multipliers (as in Ipopt's
    // s_d and the test library's residual_scale): their rounding floor scales with them.
    // Complementarity is relative to the mean multiplier (Ipopt's s_c): it bounds the slack of
    // weakly active constraints, which one large multiplier elsewhere must not loosen.
    scale_iter_ = std::max(scale_dual_, n.multiplier_max);
    const double scale_comp = std::max(scale_dual_, n.lam_mean);
    if (within_tolerance(n.stationarity, n.primal, n.complementarity, scale_comp)) {
      write_solution(qp, solution);
      return finish(SolveStatus::kSolved, "converged");
    }
    if (n.lam_max > divergence && n.primal > tol * scale_primal_) {
      write_solution(qp, solution);
      return finish(SolveStatus::kInfeasible, "dual diverged");
    }
    // Keep the best iterate (largest residual relative to its tolerance): when the barrier
    // weights outgrow double precision the iterates can get worse, and any non-solved exit
    // below returns the best one seen.
    const double merit = std::max({n.stationarity / (tol * scale_iter_),
                                   n.primal / (tol * scale_primal_),
                                   n.complementarity / (tol * scale_comp)});
    if (merit < best_merit) {
      best_merit = merit;
      best_iteration = it;
      pending_best = true;
    }
    if (it >= settings_.max_iterations) {
      return finish(SolveStatus::kIterationLimit, "max iterations");
    }
    if (it - best_iteration >= kNoProgressIterations) {
      return finish(SolveStatus::kIterationLimit, "no progress");
    }
    if (!factorize(qp)) {
      return finish(SolveStatus::kNumericalError, "not pos. def.");
    }
    if (num_inequalities_ == 0) {
      solve_newton(qp, 0.0, kRefinementPasses);
      flush_best();
      take_step(1.0);
      continue;
    }
    // Mehrotra predictor (affine scaling, sigma = 0) ...
    solve_newton(qp, 0.0, 0);
    // The affine step alone is enough when it already lands within the tolerance: the QP's
    // residuals are linear, so after a step alpha they are (1 - alpha) times the current ones,
    // and the complementarity products are evaluated exactly. The corrector is then skipped.
    // Its fraction to the boundary is Ipopt's tau = max(tau_min, 1 - mu): the multipliers of
    // inactive constraints reach 0 in exactly one affine step, so the boundary is about one full
    // step away and tau_min = 0.995 would leave 0.5 % of every residual (here mu ~ 1e-6). The
    // corrector keeps tau_min (the adaptive tau cost some hard QPs up to 15 more iterations).
    {
      const double tau = std::max(options_.fraction_to_boundary, 1.0 - n.mu);
      const double alpha = std::min(1.0, tau * max_step_);
      const double rest = 1.0 - alpha, margin = 0.5 * tol;
      const StepPreview after = preview_step(alpha);
      if (rest * n.primal <= margin * scale_primal_ && rest * n.stationarity <= margin * scale_iter_ &&
          after.complementarity <= margin * scale_comp) {
        // This iterate is not written: the new one replaces it as the reference below.
        pending_best = false;
        compute_nu(qp);
        double pi_nu_max = 0.0;
        take_step(alpha, &pi_nu_max);
        // The convergence test of the new iterate is the backend-independent KKT check of the
        // written solution (which the result reports anyway), with the tolerances scaled by
        // the new iterate's multipliers as in the test above: one residual pass instead of
        // two. NaN fails it (kkt_residuals keeps NaN). When it fails (rounding beyond the
        // prediction), the next iteration's own residuals decide; `solution` now holds this
        // iterate, so it becomes the best one the loop compares against.
        write_solution(qp, solution);
        const ocp::KktResiduals kkt = ocp::kkt_residuals(qp, solution);
        scale_iter_ = std::max({scale_dual_, pi_nu_max, after.lam_max});
        const double scale_comp_new = std::max(scale_dual_, after.lam_mean);
        if (kkt_within_tolerance(kkt, scale_comp_new)) {
          result.iterations = it + 1;
          return finish(SolveStatus::kSolved, "converged", &kkt);
        }
        best_merit = std::numeric_limits<double>::infinity();
        continue;
      }
    }
    const double alpha_aff = std::min(1.0, max_step_);
    const double mu_aff = preview_step(alpha_aff).mu;
    const double sigma = std::clamp(std::pow(mu_aff / n.mu, 3.0), 0.0, 1.0);
    // ... and corrector with the same factorisation.
    // The centring target never goes below what the tolerance needs: a smaller mu only
    // makes the barrier weights lam / t (and the Riccati factors) worse conditioned.
    const double sigma_mu = std::max(sigma * n.mu, 0.1 * tol * scale_comp);
    store_corrector_terms();
    solve_newton(qp, sigma_mu, kRefinementPasses);
    const double alpha = std::min(1.0, options_.fraction_to_boundary * max_step_);
    flush_best();
    take_step(alpha);
    // No progress for several iterations: blocked by constraints that cannot hold.
    stalled = alpha < 1e-10 ? stalled + 1 : 0;
    if (stalled >= 3) {
      return finish(n.primal > tol * scale_primal_ ? SolveStatus::kInfeasible
                                                   : SolveStatus::kNumericalError,
                    "step stalled");
    }
  }
}

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
