#pragma once
// Internals of the riccati backend: the interior point method over the per-stage workspace of
// stage.hpp. Its member functions are defined by seam: the problem cache and structure detection
// (cache.cpp), the iterate (iterate.cpp), the residuals (residuals.cpp), the factorisation
// (factorization.cpp), the Newton step (newton.cpp) and the interior point loop (ipm.cpp).
#include <cstdint>
#include <memory>
#include <vector>

#include "solvers/riccati/stage.hpp"

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {

/// The interior point method. One object per solver instance; reuse it across solves.
class RiccatiIpm {
 public:
  RiccatiIpm(const SolverSettings& settings, const RiccatiOptions& options)
      : settings_(settings), options_(options) {}

  /// One solve (see riccati_solver.hpp); the workspace is kept for the next call.
  SolveResult solve(const OcpQp& qp, const OcpSolution* warm_start,
                    OcpSolution& solution);

  /// Workspace for horizons up to N, every page written (and the shortcut's, when it is on).
  void reserve(int N);

  /// The active-set shortcut (shortcut.cpp), run by the instance that owns this one on a QP
  /// that passed validate with this instance's compare_cached flags: true when the QP is
  /// solved with every inequality inactive but the terminal ellipsoid, verified by the IPM's
  /// convergence test; `solution` is then the answer and kkt its backend-independent KKT
  /// residuals (on false, `solution` may hold a rejected candidate).
  bool solve_lq_shortcut(const OcpQp& qp, OcpSolution& solution, ocp::KktResiduals& kkt);

  /// The inequalities after a step, without taking it (preview_step).
  struct StepPreview {
    double mu = 0.0, complementarity = 0.0;  // mean and largest product after the step
    double lam_mean = 0.0, lam_max = 0.0;    // inequality multipliers after the step
  };

 private:
  /// Norms of the current iterate's residuals (compute_residuals).
  struct Norms {
    double stationarity = 0.0, primal = 0.0, complementarity = 0.0, mu = 0.0, lam_max = 0.0;
    double multiplier_max = 0.0;  // over every multiplier, pi and nu included
    double lam_mean = 0.0;        // mean inequality multiplier
  };
  /// Residuals of a lower/upper bound pair on z: r of each, their multipliers added to grad,
  /// and their share of the norms and of the complementarity and multiplier sums.
  template <int n>
  static void bound_pair_residuals(BoundBlock<n>& lo, BoundBlock<n>& hi,
                                   const Eigen::Matrix<double, n, 1>& z,
                                   Eigen::Matrix<double, n, 1>& grad, Norms& norms,
                                   double& comp_sum, double& lam_sum);

  /// The convergence test, on the solver's own residuals or on the KKT check of a written
  /// solution (scale_iter_ and scale_comp from the multipliers of the iterate tested).
  bool within_tolerance(double stationarity, double primal, double complementarity,
                        double scale_comp) const;
  /// The same on the backend-independent KKT check, its dual residual included (the affine-step
  /// exit and the active-set shortcut).
  bool kkt_within_tolerance(const ocp::KktResiduals& kkt, double scale_comp) const;
  bool warm_start_matches(const OcpQp& qp, const OcpSolution& ws) const;
  /// No multiplier above threshold but the terminal one (the shortcut's guess of the next QP).
  static bool only_terminal_active(const OcpSolution& sol, double threshold);
  /// checked_[k]: ocp::kChecked* flags of the parts of stage k that are bitwise the cached
  /// ones (Q_seen, R_seen; A_seen, B_seen, E_seen), which passed validate in an earlier solve.
  void compare_cached(const OcpQp& qp);
  void load_data(const OcpQp& qp);  // after validate passed (checked_ set)
  /// allow_lqr: a cold start may use the unconstrained LQ optimum (needs a factorisation).
  void initialize(const OcpQp& qp, const OcpSolution* warm_start, bool allow_lqr);
  Norms compute_residuals(const OcpQp& qp);
  double hard_violation(const OcpQp& qp) const;  // of the current primal, l1
  bool factorize(const OcpQp& qp);  // false: R + B'PB or E H^-1 E' not positive definite
  /// Newton direction for the centring target sigma_mu, with up to refinement_passes
  /// passes of iterative refinement on the condensed system.
  void solve_newton(const OcpQp& qp, double sigma_mu, int refinement_passes);
  void build_rhs(const OcpQp& qp, double sigma_mu);
  /// rhs_* -> dx, du, pi_lin (and nu_lin when with_nu).
  void riccati_solve(const OcpQp& qp, bool with_nu);
  void compute_nu(const OcpQp& qp);
  void refine(const OcpQp& qp, int refinement_passes);
  double condensed_residual(const OcpQp& qp);  // rhs_* += K z (in place), its norm
  void apply_hessian(const OcpQp& qp, int k, StateVector& hx, InputVector& hu) const;
  void recover_inequalities(const OcpQp& qp);
  /// Largest alpha <= cap keeping one stage's slacks and multipliers nonnegative.
  static double stage_max_step(const StageWork& S, double cap);
  /// The inequalities after a step alpha, without taking it (one pass): the mean and the
  /// largest product (t + alpha dt)(lam + alpha dlam), and the mean and the largest multiplier
  /// lam + alpha dlam (pi and nu come from take_step).
  StepPreview preview_step(double alpha) const;
  void store_corrector_terms();
  /// pi_nu_max (may be null): raised to the largest |pi|, |nu| after the step.
  void take_step(double alpha, double* pi_nu_max = nullptr);
  void write_solution(const OcpQp& qp, OcpSolution& solution) const;

  SolverSettings settings_;
  RiccatiOptions options_;
  int N_ = 0;
  int num_inequalities_ = 0;
  bool equality_rank_ok_ = true;
  double scale_dual_ = 1.0, scale_primal_ = 1.0;  // cost gradients; data of the constraints
  double scale_iter_ = 1.0;  // scale_dual_ and the current multipliers
  std::vector<StageWork> stages_;  // capacity: largest N + 1 seen
  std::vector<std::uint8_t> checked_;  // of compare_cached, one per stage
  TerminalWork terminal_;
  double max_step_ = 0.0;  // of the last recover_inequalities: the step to the boundary

  RiccatiIpm& shortcut();  // the shortcut's instance, made on first use

  // The active-set shortcut: the instance whose workspace keeps the LQ factorisation (made on
  // first use), and whether the last answer had no active inequality but the terminal one.
  std::unique_ptr<RiccatiIpm> shortcut_;
  bool shortcut_hint_ = true;
  // In the shortcut's instance: the LQ factorisation in stages_ is valid for lq_N_ and, with a
  // terminal set, the tables of P = L L' and L'G L = V diag(l) V' (shortcut.cpp).
  bool lq_valid_ = false, lq_terminal_ = false;
  int lq_N_ = 0;
  StateMatrix lq_P_ = StateMatrix::Zero(), lq_L_ = StateMatrix::Zero(), lq_V_ = StateMatrix::Zero();
  StateVector lq_l_ = StateVector::Zero();
};

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
