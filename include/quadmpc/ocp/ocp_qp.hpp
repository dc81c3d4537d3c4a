#pragma once
// The MPC's optimal-control QP as solver-independent, stage-wise data (acados/HPIPM style).
//
//   minimise   sum_{k=0}^{N-1} [ 1/2 x_k'Q_k x_k + q_k'x_k + 1/2 u_k'R_k u_k + r_k'u_k ]
//              + 1/2 x_N'Q_N x_N + q_N'x_N  +  sum_k  w_k' s_k
//   subject to x_0 = x0                                            (initial state, fixed)
//              x_{k+1} = A_k x_k + B_k u_k + b_k,      k = 0..N-1  (dynamics)
//              x_lb_k <= x_k <= x_ub_k,                k = 1..N    (state bounds; none at k = 0)
//              u_lb_k <= u_k <= u_ub_k,                k = 0..N-1  (input bounds)
//              G_k x_k + D_k u_k - s_k <= g_k,         k = 0..N    (general rows, D_N unused)
//              s_k >= 0, and s_k(i) = 0 where soft_k(i) == 0 (hard row)
//              E_k u_k = e_k,                          k = 0..N-1  (input equalities)
//              (x_N - c)'P (x_N - c) <= level          (terminal ellipsoid, if active)
//
// A row i of the general constraints is soft when soft_k(i) > 0: its slack s_k(i) >= 0 is
// penalised by the exact L1 weight w = soft_k(i). Bounds of +-infinity mean "no bound".
// All storage is fixed-capacity (no heap allocation when the sizes change between steps).
// The types are templates on the model's state count NX (Basic*<NX>); the plain names are the
// paper model's (NX = 10).
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "quadmpc/common/types.hpp"

namespace quadmpc::ocp {

inline constexpr int kMaxGeneral = 40;   ///< general rows per stage (obstacle halfplanes)
inline constexpr int kMaxEquality = 4;   ///< input equalities per stage
inline constexpr double kInf = std::numeric_limits<double>::infinity();

template <int NX>
using GeneralStateMatrixN = Eigen::Matrix<double, Eigen::Dynamic, NX, Eigen::RowMajor, kMaxGeneral, NX>;
using GeneralStateMatrix = GeneralStateMatrixN<kStates>;
using GeneralInputMatrix = Eigen::Matrix<double, Eigen::Dynamic, kInputs, Eigen::RowMajor, kMaxGeneral, kInputs>;
using GeneralVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxGeneral, 1>;
using EqualityMatrix = Eigen::Matrix<double, Eigen::Dynamic, kInputs, Eigen::RowMajor, kMaxEquality, kInputs>;
using EqualityVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxEquality, 1>;

/// One stage k of the QP. Stage N uses only the state parts (Q, q, x bounds, G, g, soft).
template <int NX>
struct BasicStage {
  QUADMPC_MODEL_TYPES(NX);
  using GeneralStateMatrix = GeneralStateMatrixN<NX>;
  StateMatrix A = StateMatrix::Identity();
  InputMatrix B = InputMatrix::Zero();
  StateVector b = StateVector::Zero();

  StateMatrix Q = StateMatrix::Zero();          ///< symmetric PSD
  StateVector q = StateVector::Zero();
  InputWeightMatrix R = InputWeightMatrix::Identity();  ///< symmetric PD
  InputVector r = InputVector::Zero();

  StateVector x_lb = StateVector::Constant(-kInf);
  StateVector x_ub = StateVector::Constant(kInf);
  InputVector u_lb = InputVector::Constant(-kInf);
  InputVector u_ub = InputVector::Constant(kInf);

  GeneralStateMatrix G;   ///< ng x nx
  GeneralInputMatrix D;   ///< ng x nu
  GeneralVector g;        ///< ng
  GeneralVector soft;     ///< ng: 0 = hard row, > 0 = L1 penalty weight of its slack

  EqualityMatrix E;       ///< ne x nu
  EqualityVector e;       ///< ne

  int num_general() const { return static_cast<int>(g.size()); }
  int num_equality() const { return static_cast<int>(e.size()); }
  /// Sets the number of general rows (zero-filled) without heap allocation.
  void resize_general(int ng) {
    G.setZero(ng, kStates); D.setZero(ng, kInputs); g.setZero(ng); soft.setZero(ng);
  }
  void resize_equality(int ne) { E.setZero(ne, kInputs); e.setZero(ne); }
};
using Stage = BasicStage<kStates>;

/// (x_N - center)' P (x_N - center) <= level.
template <int NX>
struct BasicTerminalSet {
  QUADMPC_MODEL_TYPES(NX);
  bool active = false;
  StateMatrix P = StateMatrix::Identity();  ///< symmetric PD
  StateVector center = StateVector::Zero();
  double level = 0.0;
};
using TerminalSet = BasicTerminalSet<kStates>;

/// The whole QP. stages has N + 1 entries (the last one is the terminal stage).
template <int NX>
struct BasicOcpQp {
  QUADMPC_MODEL_TYPES(NX);
  using Stage = BasicStage<NX>;
  using TerminalSet = BasicTerminalSet<NX>;
  int horizon = 0;  ///< N
  StateVector x0 = StateVector::Zero();
  std::vector<Stage> stages;
  TerminalSet terminal;

  /// Sizes the problem for horizon N (allocates only when N exceeds the previous capacity).
  void resize(int N) { horizon = N; if (static_cast<int>(stages.size()) < N + 1) stages.resize(N + 1); }
};
using OcpQp = BasicOcpQp<kStates>;

/// Primal-dual solution. Multiplier convention (Lagrangian, all inequality multipliers >= 0):
///   L = f + sum_k pi_k'(A_k x_k + B_k u_k + b_k - x_{k+1}) + lam0'(x0 - x_0)
///         + sum_k [ mu_x_ub'(x_k - x_ub) + mu_x_lb'(x_lb - x_k) + mu_u_ub'(u_k - u_ub)
///                   + mu_u_lb'(u_lb - u_k) + mu_g'(G x + D u - s - g) - mu_s's + nu'(E u - e) ]
///         + mu_terminal ((x_N - c)'P(x_N - c) - level)
/// Multipliers of infinite bounds are zero. Hard general rows have s = 0 and mu_s free (unused).
template <int NX>
struct BasicOcpSolution {
  QUADMPC_MODEL_TYPES(NX);
  std::vector<StateVector> x;        ///< N + 1
  std::vector<InputVector> u;        ///< N
  std::vector<GeneralVector> s;      ///< N + 1 slacks of general rows
  std::vector<StateVector> pi;       ///< N dynamics multipliers
  StateVector lam0 = StateVector::Zero();
  std::vector<StateVector> mu_x_lb, mu_x_ub;  ///< N + 1 (entry 0 unused, zero)
  std::vector<InputVector> mu_u_lb, mu_u_ub;  ///< N
  std::vector<GeneralVector> mu_g, mu_s;      ///< N + 1
  std::vector<EqualityVector> nu;             ///< N
  double mu_terminal = 0.0;

  /// Sizes every vector for qp (general and equality rows included) and zeroes it.
  void resize_like(const BasicOcpQp<NX>& qp);
};
using OcpSolution = BasicOcpSolution<kStates>;

/// Objective value of (x, u, s) for qp.
template <int NX>
double objective(const BasicOcpQp<NX>& qp, const BasicOcpSolution<NX>& sol);

/// Backend-independent KKT residuals (infinity norms), to verify any solver's answer.
struct KktResiduals {
  double stationarity = 0.0;     ///< |grad_z L|
  double primal = 0.0;           ///< largest equality or inequality violation
  double dual = 0.0;             ///< largest negative part of an inequality multiplier
  double complementarity = 0.0;  ///< largest |multiplier * constraint slack|
  double max() const;
};

/// The residuals of sol as a KKT point of qp. A NaN in any entry the check reads makes the
/// residual it enters (and max()) NaN, so a NaN iterate never passes a tolerance.
template <int NX>
KktResiduals kkt_residuals(const BasicOcpQp<NX>& qp, const BasicOcpSolution<NX>& sol);

/// Parts of a stage a caller has already validated (bit flags of `checked` in validate).
inline constexpr std::uint8_t kCheckedWeights = 1;   ///< Q and R: finite and symmetric
inline constexpr std::uint8_t kCheckedDynamics = 2;  ///< A, B and E: finite

/// Checks the sizes and finiteness of qp; returns an empty string when it is well formed,
/// otherwise what is wrong (used by the solvers before they touch the data). checked (empty,
/// or one entry per stage): flags of the parts of stage k that are bitwise those of a problem
/// that passed validate before, whose finiteness and symmetry checks are skipped (a solver
/// that caches them compares them anyway; the size checks always run).
template <int NX>
std::string validate(const BasicOcpQp<NX>& qp, std::span<const std::uint8_t> checked = {});

}  // namespace quadmpc::ocp
