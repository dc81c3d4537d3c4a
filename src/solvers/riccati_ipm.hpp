#pragma once
// Internals of the riccati backend: the interior point method and its preallocated workspace.
//
// The namespace is a macro so that a test can compile this implementation a second time into
// its own translation unit (with EIGEN_RUNTIME_NO_MALLOC) without clashing with the library.
#include <vector>

#include <Eigen/Core>

#include "quadmpc/ocp/ocp_qp.hpp"
#include "quadmpc/solvers/qp_solver.hpp"
#include "quadmpc/solvers/riccati_solver.hpp"

#ifndef QUADMPC_RICCATI_NS
#define QUADMPC_RICCATI_NS riccati_internal
#endif

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {

using InputSquare = Eigen::Matrix<double, kInputs, kInputs>;
using CrossMatrix = Eigen::Matrix<double, kInputs, kStates>;  ///< u-x blocks
using InputEqMatrix =
    Eigen::Matrix<double, kInputs, Eigen::Dynamic, 0, kInputs, ocp::kMaxEquality>;  ///< nu x ne
using NullMatrix =
    Eigen::Matrix<double, kInputs, Eigen::Dynamic, 0, kInputs, kInputs>;  ///< nu x (nu - ne)
using EqSquare = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, ocp::kMaxEquality,
                               ocp::kMaxEquality>;  ///< ne x ne

/// The nonzeros of a kStates x kStates matrix column by column (found once per solve): the
/// dynamics A of the MPC (a discretised double integrator chain) has 24 of 100.
struct SparseStateMatrix {
  int start[kStates + 1] = {};
  int row[kStates * kStates] = {};
  double val[kStates * kStates] = {};
  bool upper = false;  // no nonzero below the diagonal: U A is upper triangular for upper U
  void assign(const StateMatrix& A);
};

/// A set of simple bounds sgn * (z - bound) <= 0 written as sgn * (z - bound) + t = 0, t >= 0,
/// with multiplier lam >= 0. Infinite bounds are masked out (mask 0, t 1, lam 0, bound 0).
template <int n>
struct BoundBlock {
  using Vec = Eigen::Matrix<double, n, 1>;
  Vec bound, mask, t, lam;  // data and iterate
  Vec r;                    // primal residual sgn * (z - bound) + t
  Vec beta, dt, dlam;       // Newton: dlam = (lam / t) * sgn * dz + beta
  Vec corr;                 // Mehrotra second-order term dt_aff * dlam_aff
  Vec w;                    // barrier weight mask * lam / t (set by factorize)
};

/// Per-stage iterates, residuals, Riccati factors and directions (allocated once).
struct StageWork {
  // Primal-dual iterate.
  StateVector x, pi;  // pi: multiplier of x_{k+1} = A x_k + B u_k + b_k
  InputVector u;
  ocp::EqualityVector nu;
  BoundBlock<kStates> xl, xu;  // sgn -1 (lower), +1 (upper)
  BoundBlock<kInputs> ul, uu;
  // General rows G x + D u - s - g + t = 0; soft rows also have s >= 0 with multiplier lam_s.
  ocp::GeneralVector t, lam, s, lam_s, soft_mask;
  // Residuals.
  ocp::GeneralVector r_g, r_w;   // row residual, slack stationarity w - lam - lam_s (soft)
  StateVector r_dyn;             // A x + B u + b - x_{k+1}
  ocp::EqualityVector r_eq;      // E u - e
  StateVector grad_x;            // Lagrangian gradient without the pi and nu terms
  InputVector grad_u;
  // Newton system (condensed barrier terms and Riccati factors).
  ocp::GeneralVector d_eff, beta_eff, beta_g, beta_s, corr, corr_s;
  ocp::GeneralVector dt, dlam, ds, dlam_s;
  // Square-root Riccati factors of the stage Hessian over (w, x), w = T' u: its Cholesky factor
  // is [Lv 0; Lxv U'] with P_k = U'U, U upper triangular (for k = N: of the terminal Hessian).
  InputSquare Lv, Lvi;  // Lvi = Lv^-1: the vector passes multiply, no division chains
  Eigen::Matrix<double, kStates, kInputs> Lxv;
  StateMatrix U;
  // Structure of the stage's data (iteration independent, set in load_data): A's nonzeros,
  // B T, the columns of G and of D that hold a nonzero (the halfplanes touch x and y only).
  SparseStateMatrix As;
  InputMatrix BT;
  // The A, B, E the structure above (and the equality basis below) were computed from: a
  // solve whose data match (the MPC's dynamics and yaw equality never change) reuses them.
  bool structure_valid = false, structure_eq_ok = true;
  StateMatrix A_seen;
  InputMatrix B_seen;
  ocp::EqualityMatrix E_seen;
  // Q and R diagonal (the MPC's weights are): their products take the diagonal only.
  bool q_diag = false, r_diag = false, weights_valid = false;
  StateMatrix Q_seen;
  InputSquare R_seen;
  int g_cols[kStates] = {}, d_cols[kInputs] = {};
  int n_g_cols = 0, n_d_cols = 0;
  // Those columns, contiguous (G and D are row-major): Gc.col(a) = G.col(g_cols[a]).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, ocp::kMaxGeneral, kStates> Gc;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, ocp::kMaxGeneral, kInputs> Dc;
  StateVector p;                   // linear term of the cost-to-go
  InputSquare Ht;                  // R~: R + input barriers + D' d D
  InputSquare Mww0;                // T'R~T with the fixed inputs' unit pivots (lower triangle)
  StateMatrix Qt;                  // Q~: Q + state barriers + G' d G (lower triangle)
  CrossMatrix St;                  // S~: D' d G
  // diag(d_eff) Dc (only when D has a nonzero column)
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, ocp::kMaxGeneral, kInputs> DD;
  InputVector lw, du_p;            // Lv^-1 g_w; the inputs fixed by the equality
  InputSquare T = InputSquare::Identity();  // [Zb Yb]: null(E) then range(E')
  int nz = kInputs;                         // columns of Zb (free inputs)
  // Right-hand side of the condensed system (q_hat, r_hat, dynamics, equality residuals).
  StateVector rhs_x, rhs_dyn;
  InputVector rhs_u;
  ocp::EqualityVector rhs_eq;
  // Refinement: the accumulated direction.
  StateVector acc_dx, acc_pi;
  InputVector acc_du;
  ocp::EqualityVector acc_nu;
  InputEqMatrix Yb;    // orthonormal basis of range(E'), E' = Yb R
  NullMatrix Zb;       // orthonormal basis of null(E)
  EqSquare Rinv, RinvT;
  // The same maps zero-padded to fixed size: du_p = Pe e_res (columns >= ne zero) and
  // nu = Nu g (rows >= ne zero), Pe = -Yb R^-T, Nu = -R^-1 Yb'.
  InputSquare Pe = InputSquare::Zero(), Nu = InputSquare::Zero();
  bool cross = false;  // D has a nonzero column: S~ = D' d G is not zero
  // Directions.
  StateVector dx, pi_lin;
  InputVector du;
  ocp::EqualityVector nu_lin;
};

/// Terminal ellipsoid h(x_N) = (x_N - c)'P(x_N - c) - level, as h + t = 0, t >= 0.
struct TerminalWork {
  bool active = false;
  double t = 1.0, lam = 0.0, r = 0.0, beta = 0.0, dt = 0.0, dlam = 0.0, corr = 0.0;
  StateVector grad = StateVector::Zero();  // 2 P (x_N - c)
};

/// The interior point method. One object per solver instance; reuse it across solves.
class RiccatiIpm {
 public:
  RiccatiIpm(const SolverSettings& settings, const RiccatiOptions& options)
      : settings_(settings), options_(options) {}

  SolveResult solve(const ocp::OcpQp& qp, const ocp::OcpSolution* warm_start,
                    ocp::OcpSolution& solution);

  struct StepPreview {
    double mu = 0.0, complementarity = 0.0;  // mean and largest product after the step
    double lam_mean = 0.0, lam_max = 0.0;    // inequality multipliers after the step
  };

 private:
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

  bool warm_start_matches(const ocp::OcpQp& qp, const ocp::OcpSolution& ws) const;
  /// checked_[k]: ocp::kChecked* flags of the parts of stage k that are bitwise the cached
  /// ones (Q_seen, R_seen; A_seen, B_seen, E_seen), which passed validate in an earlier solve.
  void compare_cached(const ocp::OcpQp& qp);
  void load_data(const ocp::OcpQp& qp);  // after validate passed (checked_ set)
  /// allow_lqr: a cold start may use the unconstrained LQ optimum (needs a factorisation).
  void initialize(const ocp::OcpQp& qp, const ocp::OcpSolution* warm_start, bool allow_lqr);
  Norms compute_residuals(const ocp::OcpQp& qp);
  double hard_violation(const ocp::OcpQp& qp) const;  // of the current primal, l1
  bool factorize(const ocp::OcpQp& qp);  // false: R + B'PB or E H^-1 E' not positive definite
  /// Newton direction for the centring target sigma_mu, with up to refinement_passes
  /// passes of iterative refinement on the condensed system.
  void solve_newton(const ocp::OcpQp& qp, double sigma_mu, int refinement_passes);
  void build_rhs(const ocp::OcpQp& qp, double sigma_mu);
  /// rhs_* -> dx, du, pi_lin (and nu_lin when with_nu).
  void riccati_solve(const ocp::OcpQp& qp, bool with_nu);
  void compute_nu(const ocp::OcpQp& qp);
  void refine(const ocp::OcpQp& qp, int refinement_passes);
  double condensed_residual(const ocp::OcpQp& qp);  // rhs_* += K z (in place), its norm
  void apply_hessian(const ocp::OcpQp& qp, int k, StateVector& hx, InputVector& hu) const;
  void recover_inequalities(const ocp::OcpQp& qp);
  /// Largest alpha <= cap keeping one stage's slacks and multipliers nonnegative.
  static double stage_max_step(const StageWork& S, double cap);
  /// The inequalities after a step alpha, without taking it (one pass): the mean and the
  /// largest product (t + alpha dt)(lam + alpha dlam), and the mean and the largest multiplier
  /// lam + alpha dlam (pi and nu come from take_step).
  StepPreview preview_step(double alpha) const;
  void store_corrector_terms();
  /// pi_nu_max (may be null): raised to the largest |pi|, |nu| after the step.
  void take_step(double alpha, double* pi_nu_max = nullptr);
  void write_solution(const ocp::OcpQp& qp, ocp::OcpSolution& solution) const;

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
};

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
