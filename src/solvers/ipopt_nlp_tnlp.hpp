#pragma once
// Internal: the nonlinear MPC's NLP (solvers/nlp_solver.hpp) as an Ipopt TNLP, with exact first
// and second derivatives.
//
// The QP's TNLP (ipopt_tnlp.hpp), its layout and conventions, with other dynamics rows:
// variables stage by stage [x_k (12), u_k (4, k < N), s_k (one per soft row of stage k)];
// constraints
//   x_0                                   in [x0, x0]      (lambda = -lam0)
//   phi(x_k, u_k, d) - x_{k+1}            in [0, 0]        (lambda = pi_k)
//   G_k x_k + D_k u_k - s_k (soft only)   in [-inf, g_k]   (lambda = mu_g_k)
//   E_k u_k                               in [e_k, e_k]    (lambda = nu_k)
//   (x_N - c)'P(x_N - c)                  in [-inf, level] (lambda = mu_terminal)
// with state, input and slack bounds as variable bounds (z_L = mu_*_lb, mu_s; z_U = mu_*_ub).
// Besides the start (set_problem, start_slack), only the dynamics rows differ from the QP's
// (OcpTnlp's customisation point): their Jacobian is NonlinearModel::linearize's, and they add
// sum_k pi_k' phi''(x_k, u_k) to the Lagrangian's Hessian.
//
// phi reads neither positions nor velocities (their right-hand sides are v and a function of
// the attitude, the forces and the wind), so phi is affine in them through any number of RK4
// steps: d phi / d(p, v) is the constant [I, dt I; 0, I; 0, 0], and the second derivatives of
// every output are nonzero only among z = (x(6..11), u) (model order: phi, theta, phidot,
// thetadot, psi, r, then the four inputs): one 10 x 10 block per stage.
#include "quadmpc/model/nonlinear_model.hpp"
#include "solvers/ipopt_tnlp.hpp"

namespace quadmpc::solvers::internal {

/// The variables phi is nonlinear in: the six attitude and rate states (model indices 6..11),
/// then the four inputs.
inline constexpr int kCurvedStateBegin = 6;
inline constexpr int kCurvedStates = kFullStates - kCurvedStateBegin;
inline constexpr int kCurvedVariables = kCurvedStates + kInputs;
using CurvedHessian = Eigen::Matrix<double, kCurvedVariables, kCurvedVariables>;

/// The Hessian of w' phi(s, u, d) in z = (s(6..11), u), 10 x 10 and symmetric, by forward-over-
/// forward automatic differentiation (nested Eigen::AutoDiffScalar) through the same RK4 steps
/// as NonlinearModel::step; every other second derivative of w' phi is zero. Returns phi(s, u, d).
model::NonlinearModel::State weighted_dynamics_hessian(const model::NonlinearModel& dynamics,
                                                       const model::NonlinearModel::State& s,
                                                       const InputVector& u, const DisturbanceVector& d,
                                                       const model::NonlinearModel::State& w,
                                                       CurvedHessian& H);

class NlpTnlp final : public OcpTnlp<kFullStates> {
 public:
  /// Points the TNLP at the problem of the next OptimizeTNLP call (every pointer must outlive
  /// it) and lays out the variables and constraints. `start` (may be null) gives the primal
  /// start when it has qp's horizon and finite x, u (otherwise it is dropped: x_k = x0,
  /// u_k = 0); its multipliers are used, when `use_multipliers`, if they are sized like qp's,
  /// finite and not all zero (has_multiplier_start()).
  void set_problem(const OcpQp& qp, const model::NonlinearModel& dynamics, const DisturbanceVector& d,
                   const OcpSolution* start, bool use_multipliers, OcpSolution& out);

 private:
  // The dynamics rows phi(x_k, u_k, d) - x_{k+1} = 0.
  void dynamics_rows(const Stage& st, StateSeg xk, InputSeg uk, StateSeg x_next,
                     Eigen::Map<StateVector> g) const override;
  StateVector dynamics_rhs(const Stage& st) const override { return StateVector::Zero(); }
  bool dynamics_entry(const Stage& st, int i, int j) const override;
  void dynamics_jacobian(const Stage& st, StateSeg xk, InputSeg uk, StateMatrix& A,
                         InputMatrix& B) const override;
  int curved_begin() const override { return kCurvedStateBegin; }
  void dynamics_hessian(StateSeg xk, InputSeg uk, StateSeg pi, StageHessian& H) const override;
  /// A slack the start does not give (or gives as not finite): the row's violation at the
  /// start (0 if it holds).
  double start_slack(int k, int i, const double* x) const override;

  const model::NonlinearModel* dynamics_ = nullptr;
  DisturbanceVector d_ = DisturbanceVector::Zero();
};

}  // namespace quadmpc::solvers::internal
