#pragma once
// Internal: the OcpQp as an Ipopt TNLP (sparse, exact first and second derivatives), and the
// base of the nonlinear MPC's NLP (ipopt_nlp_tnlp.hpp), which replaces the dynamics rows.
//
// Variables, stage by stage: [x_k (NX), u_k (4, k < N), s_k (one per soft row of stage k)].
// Constraints:
//   x_0                                   in [x0, x0]      (lambda = -lam0)
//   A_k x_k + B_k u_k - x_{k+1}           in [-b_k, -b_k]  (lambda = pi_k)
//   G_k x_k + D_k u_k - s_k (soft only)   in [-inf, g_k]   (lambda = mu_g_k)
//   E_k u_k                               in [e_k, e_k]    (lambda = nu_k)
//   (x_N - c)'P(x_N - c)                  in [-inf, level] (lambda = mu_terminal)
// State, input and slack bounds are variable bounds (z_L = mu_*_lb, mu_s; z_U = mu_*_ub).
//
// Ipopt's convention (3.11 documentation, and eval_h's "obj_factor * f + sum lambda_i g_i"):
//   grad f + J' lambda - z_L + z_U = 0,  z_L, z_U >= 0,
// with lambda_i >= 0 when the upper side of g_i is active and <= 0 for the lower side. So
// every constraint written above as "value <= upper" or as an equality whose Lagrangian term
// in OcpSolution reads +multiplier'(value - rhs) maps with a plus sign; x_0 = x0 enters
// OcpSolution as lam0'(x0 - x_0), hence lam0 = -lambda.
#include <array>
#include <vector>

#include <IpTNLP.hpp>

#include "quadmpc/ocp/ocp_qp.hpp"

namespace quadmpc::solvers::internal {

/// A start's stage-k general-row parts are usable when their sizes match.
template <int NX>
bool rows_match(const ocp::BasicOcpSolution<NX>& w, const ocp::BasicStage<NX>& st, int k) {
  const int ng = st.num_general();
  return w.s[k].size() == ng && w.mu_g[k].size() == ng && w.mu_s[k].size() == ng;
}

template <int NX>
class OcpTnlp : public Ipopt::TNLP {
 public:
  QUADMPC_MODEL_TYPES(NX);
  using OcpQp = ocp::BasicOcpQp<NX>;
  using OcpSolution = ocp::BasicOcpSolution<NX>;
  using Stage = ocp::BasicStage<NX>;

  /// Points the TNLP at the problem of the next OptimizeTNLP call (all pointers must outlive
  /// it; warm may be null) and lays out the variables and constraints. The warm start gives
  /// the primal start and the multipliers; it is dropped when its horizon differs. No
  /// allocation once the buffers have grown to the largest problem seen.
  void set_problem(const OcpQp& qp, const OcpSolution* warm, OcpSolution& out);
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

 protected:
  using StateSeg = Eigen::Map<const StateVector>;
  using InputSeg = Eigen::Map<const InputVector>;
  /// Second derivatives in one stage's z_k = (x_k, u_k).
  using StageHessian = Eigen::Matrix<double, NX + kInputs, NX + kInputs>;

  struct StageLayout {
    int x = 0, u = 0;          ///< first variable index of x_k, u_k (u unused at k = N)
    int dyn = 0, gen = 0, eq = 0;  ///< first constraint row of each block
    std::array<int, ocp::kMaxGeneral> slack{};  ///< variable index of row i's slack, -1 if hard
  };

  /// set_problem's work: `start` (may be null) is the primal start, its multipliers are used
  /// when `multipliers`.
  void lay_out(const OcpQp& qp, const OcpSolution* start, bool multipliers, OcpSolution& out);

  // The dynamics rows of stage k < N, here the QP's A_k x_k + B_k u_k - x_{k+1} = -b_k: what
  // a TNLP with other dynamics overrides.
  /// The rows' values at (x_k, u_k, x_{k+1}), and their right-hand side (both bounds).
  virtual void dynamics_rows(const Stage& st, StateSeg xk, InputSeg uk, StateSeg x_next,
                             Eigen::Map<StateVector> g) const;
  virtual StateVector dynamics_rhs(const Stage& st) const { return -st.b; }
  /// Whether entry (i, j) of the rows' Jacobian in z_k = (x_k, u_k) is in the structure, and
  /// its values d/dx_k (A) and d/du_k (B) at (x_k, u_k) (the -I in x_{k+1} is added here).
  /// The structural zeros of A_k and B_k are left out (the Euler hover model is very sparse).
  virtual bool dynamics_entry(const Stage& st, int i, int j) const;
  virtual void dynamics_jacobian(const Stage& st, StateSeg xk, InputSeg uk, StateMatrix& A,
                                 InputMatrix& B) const;
  /// The rows' second derivatives are nonzero only among z_k(c), z_k(c + 1), ... for
  /// c = curved_begin() (none here); dynamics_hessian sets H's entries among those to
  /// sum_i pi(i) phi_i'' at (x_k, u_k) (the others are not read).
  virtual int curved_begin() const { return NX + kInputs; }
  virtual void dynamics_hessian(StateSeg xk, InputSeg uk, StateSeg pi, StageHessian& H) const {}
  /// The start of soft row i's slack at stage k (x holds the start's x_k and u_k): the start's
  /// s (at least 0) where its row counts match, else 0.
  virtual double start_slack(int k, int i, const double* x) const;

  template <int n>
  static Eigen::Map<const Eigen::Matrix<double, n, 1>> seg(const double* x, int offset) {
    return Eigen::Map<const Eigen::Matrix<double, n, 1>>(x + offset);
  }

  const OcpQp* qp_ = nullptr;
  const OcpSolution* start_ = nullptr;  ///< checked for sizes in set_problem
  std::vector<StageLayout> layout_;

 private:
  /// Calls emit(row, col, value) for every Jacobian entry, in one fixed order. x may be null
  /// (structure pass): the x-dependent entries then get value 0.
  template <typename Emit>
  void for_each_jacobian(const double* x, Emit&& emit) const;
  /// Same for the lower triangle of the Lagrangian Hessian (x, lambda null: structure pass).
  template <typename Emit>
  void for_each_hessian(const double* x, double obj_factor, const double* lambda,
                        Emit&& emit) const;

  bool multipliers_ = false;
  OcpSolution* out_ = nullptr;
  int n_ = 0, m_ = 0, nnz_jac_ = 0, nnz_hess_ = 0;
  int terminal_row_ = -1;  ///< -1 when the terminal set is inactive
  bool finalized_ = false;
};

}  // namespace quadmpc::solvers::internal
