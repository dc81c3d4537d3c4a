#pragma once
// Internal: the nonlinear MPC's NLP (solvers/nlp_solver.hpp) as an Ipopt TNLP, with exact first
// and second derivatives.
//
// Layout and conventions are those of the QP's TNLP (ipopt_tnlp.hpp): variables stage by stage
// [x_k (12), u_k (4, k < N), s_k (one per soft row of stage k)]; constraints
//   x_0                                   in [x0, x0]      (lambda = -lam0)
//   phi(x_k, u_k, d) - x_{k+1}            in [0, 0]        (lambda = pi_k)
//   G_k x_k + D_k u_k - s_k (soft only)   in [-inf, g_k]   (lambda = mu_g_k)
//   E_k u_k                               in [e_k, e_k]    (lambda = nu_k)
//   (x_N - c)'P(x_N - c)                  in [-inf, level] (lambda = mu_terminal)
// with state, input and slack bounds as variable bounds (z_L = mu_*_lb, mu_s; z_U = mu_*_ub).
// Only the dynamics rows differ from the QP's: their Jacobian is NonlinearModel::linearize's,
// and they add sum_k pi_k' phi''(x_k, u_k) to the Lagrangian's Hessian.
//
// phi reads neither positions nor velocities (their right-hand sides are v and a function of
// the attitude, the forces and the wind), so phi is affine in them through any number of RK4
// steps: d phi / d(p, v) is the constant [I, dt I; 0, I; 0, 0], and the second derivatives of
// every output are nonzero only among z = (x(6..11), u) (model order: phi, theta, phidot,
// thetadot, psi, r, then the four inputs): one 10 x 10 block per stage.
#include <array>
#include <vector>

#include <IpTNLP.hpp>

#include "quadmpc/model/nonlinear_model.hpp"
#include "quadmpc/ocp/ocp_qp.hpp"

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

class NlpTnlp : public Ipopt::TNLP {
 public:
  QUADMPC_MODEL_TYPES(kFullStates);
  using OcpQp = ocp::BasicOcpQp<kFullStates>;
  using OcpSolution = ocp::BasicOcpSolution<kFullStates>;

  /// Points the TNLP at the problem of the next OptimizeTNLP call (every pointer must outlive
  /// it) and lays out the variables and constraints. `start` (may be null) gives the primal
  /// start when it has qp's horizon and finite x, u (otherwise it is dropped: x_k = x0,
  /// u_k = 0); its multipliers are used, when `use_multipliers`, if they are sized like qp's,
  /// finite and not all zero (has_multiplier_start()).
  void set_problem(const OcpQp& qp, const model::NonlinearModel& dynamics, const DisturbanceVector& d,
                   const OcpSolution* start, bool use_multipliers, OcpSolution& out);
  bool finalized() const { return finalized_; }
  /// Whether set_problem kept the start's primal part / its multipliers.
  bool has_primal_start() const { return start_ != nullptr; }
  bool has_multiplier_start() const { return multipliers_; }

  // Ipopt::TNLP
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m,
                          bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
                  Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool new_lambda,
              Ipopt::Index nele_hess, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  struct StageLayout {
    int x = 0, u = 0;              ///< first variable index of x_k, u_k (u unused at k = N)
    int dyn = 0, gen = 0, eq = 0;  ///< first constraint row of each block
    std::array<int, ocp::kMaxGeneral> slack{};  ///< variable index of row i's slack, -1 if hard
  };

  /// Calls emit(row, col, value) for every Jacobian entry, in one fixed order. x may be null
  /// (structure pass): the values are then 0.
  template <typename Emit>
  void for_each_jacobian(const double* x, Emit&& emit) const;
  /// Same for the lower triangle of the Lagrangian Hessian (x, lambda null: structure pass).
  template <typename Emit>
  void for_each_hessian(const double* x, double obj_factor, const double* lambda, Emit&& emit) const;

  const OcpQp* qp_ = nullptr;
  const model::NonlinearModel* dynamics_ = nullptr;
  DisturbanceVector d_ = DisturbanceVector::Zero();
  const OcpSolution* start_ = nullptr;
  bool multipliers_ = false;
  OcpSolution* out_ = nullptr;
  std::vector<StageLayout> layout_;
  int n_ = 0, m_ = 0, nnz_jac_ = 0, nnz_hess_ = 0;
  int terminal_row_ = -1;  ///< -1 when the terminal set is inactive
  bool finalized_ = false;
};

}  // namespace quadmpc::solvers::internal
