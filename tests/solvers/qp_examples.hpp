#pragma once
// A library of hand-made OCP QPs on the 10-state / 4-input hover model, for every solver
// backend (in the spirit of Drake's solvers/test/quadratic_program_examples.h). Each example
// says how the solve must end and which constraint makes it interesting, so a backend's test
// only loops over all_qp_examples() and applies its own residual tolerance.
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "quadmpc/ocp/ocp_qp.hpp"
#include "quadmpc/solvers/qp_solver.hpp"

namespace quadmpc::solvers::test {

/// Euler discretisation (dt = 0.1 s) of the hover model typed in by hand, independent of the
/// model component: dx = v, dvx = g theta, dvy = -g phi, dvz = sum(u)/m, dphi = phidot,
/// dtheta = thetadot, dphidot = L(u2 - u4)/Ixx, dthetadot = L(u3 - u1)/Iyy.
struct HoverModel {
  static constexpr double kMass = 0.468;      ///< [kg]
  static constexpr double kArm = 0.225;       ///< L [m]
  static constexpr double kInertia = 4.856e-3;  ///< Ixx = Iyy [kg m^2]
  static constexpr double kGravity = 9.81;    ///< [m/s^2]
  static constexpr double kDt = 0.1;          ///< [s]
  static constexpr double kInputBound = kMass * kGravity / 4.0;  ///< |u_i| [N]
  static constexpr double kTiltBound = 0.5;   ///< |phi|, |theta| [rad]
  StateMatrix A;
  InputMatrix B;
  StateMatrix Q = StateMatrix::Identity();
  InputWeightMatrix R = 0.02 * InputWeightMatrix::Identity();
};
HoverModel hover_model();

/// Infinite-horizon LQR cost matrix of (A, B, Q, R) by iterating the Riccati recursion.
StateMatrix dare(const HoverModel& model);

struct QpExample {
  std::string name;
  ocp::OcpQp qp;
  /// kSolved, or kInfeasible: then any status other than kSolved is acceptable (a backend
  /// should say kInfeasible when it can), and it must not crash or throw.
  SolveStatus expected_status = SolveStatus::kSolved;
  /// The property that makes the example what its name says (which constraint is active,
  /// which slack is positive, ...). Returns "" when it holds, otherwise what is wrong.
  /// Empty for infeasible examples.
  std::function<std::string(const ocp::OcpQp&, const ocp::OcpSolution&)> check;
  bool unconstrained = false;  ///< only dynamics and cost: the answer equals lqr_reference()
};

/// gtest prints the name, not the bytes.
inline void PrintTo(const QpExample& ex, std::ostream* os) { *os << ex.name; }

/// Every example, at horizons 10 and 30 (names end in _N10 / _N30).
std::vector<QpExample> all_qp_examples();

/// Finite-horizon LQR answer of an unconstrained qp (dynamics, affine terms and quadratic cost
/// only), by the backward Riccati recursion P_k, p_k, K_k, k_k and a forward rollout
/// u_k = -K_k x_k - k_k. Independent of every solver backend.
struct LqrReference {
  std::vector<StateVector> x;  ///< N + 1
  std::vector<InputVector> u;  ///< N
  std::vector<GainMatrix> K;   ///< N
};
LqrReference lqr_reference(const ocp::OcpQp& qp);

/// A scale for relative residual tolerances: 1 + the largest |entry| of the cost terms, soft
/// weights and multipliers, so a tolerance reads "residual <= tol * scale".
template <int NX>
double residual_scale(const ocp::BasicOcpQp<NX>& qp, const ocp::BasicOcpSolution<NX>& sol);

}  // namespace quadmpc::solvers::test
