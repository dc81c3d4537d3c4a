#pragma once
// Problem generators for the riccati backend's tests and benchmark: a quadrotor-like
// hover model (10 states, 4 rotor forces) with obstacle halfplanes and a terminal ellipsoid,
// and random feasible QPs of the full OcpQp structure (seeded, deterministic).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "quadmpc/common/random.hpp"
#include "quadmpc/ocp/ocp_qp.hpp"

namespace quadmpc::riccati_test {

/// Hover linearisation (Euler, dt = 0.05 s) of the 10-state controller model.
inline void hover_model(StateMatrix& A, InputMatrix& B, double dt = 0.05) {
  using namespace state_index;
  constexpr double g = 9.81, m = 1.0, arm = 0.2, inertia = 0.01;
  StateMatrix Ac = StateMatrix::Zero();
  InputMatrix Bc = InputMatrix::Zero();
  Ac(kX, kVx) = Ac(kY, kVy) = Ac(kZ, kVz) = 1.0;
  Ac(kVx, kTheta) = g;
  Ac(kVy, kPhi) = -g;
  Ac(kPhi, kPhiDot) = Ac(kTheta, kThetaDot) = 1.0;
  Bc.row(kVz).setConstant(1.0 / m);
  Bc(kPhiDot, 1) = arm / inertia;
  Bc(kPhiDot, 3) = -arm / inertia;
  Bc(kThetaDot, 0) = -arm / inertia;
  Bc(kThetaDot, 2) = arm / inertia;
  A = StateMatrix::Identity() + dt * Ac + 0.5 * dt * dt * Ac * Ac;
  B = dt * Bc + 0.5 * dt * dt * Ac * Bc;
}

struct HoverOptions {
  int horizon = 30;
  int halfplanes = 5;        ///< general rows per stage: one tangent halfplane per obstacle
  bool soft = false;         ///< halfplanes soft (weight 1e3) instead of hard
  bool terminal = true;      ///< terminal ellipsoid around the target, level 0.01
  bool input_bounds = true;  ///< |u| <= 2 N
  bool tilt_bounds = true;   ///< |phi|, |theta| <= 0.3 rad
};

/// Fly from the origin towards a target (half the reach of the tilt bound in N dt seconds)
/// past cylinders: obstacle 0 sits just beside the straight line, the others further away.
/// Each stage gets, per obstacle, the halfplane tangent to it facing the straight-line point.
inline ocp::OcpQp hover_problem(const HoverOptions& o) {
  constexpr double dt = 0.05;
  ocp::OcpQp qp;
  qp.resize(o.horizon);
  StateMatrix A;
  InputMatrix B;
  hover_model(A, B, dt);
  const double T = o.horizon * dt;
  const double reach = 0.5 * (9.81 * 0.3) * T * T / 4.0;  // [m]
  const Eigen::Vector2d dir = Eigen::Vector2d(2.0, 1.0).normalized();
  const Eigen::Vector2d perp(-dir.y(), dir.x());
  StateVector target = StateVector::Zero();
  target.head<2>() = reach * dir;
  target(2) = 0.2 * reach;
  StateVector qdiag;
  qdiag << 10, 10, 10, 1, 1, 1, 1, 1, 0.1, 0.1;
  for (int k = 0; k <= o.horizon; ++k) {
    ocp::Stage& st = qp.stages[k];
    st.A = A;
    st.B = B;
    st.Q = (k == o.horizon ? 10.0 : 1.0) * qdiag.asDiagonal().toDenseMatrix();
    st.q = -st.Q * target;
    st.R = 0.1 * InputWeightMatrix::Identity();
    if (o.input_bounds) {
      st.u_lb.setConstant(-2.0);
      st.u_ub.setConstant(2.0);
    }
    if (o.tilt_bounds && k >= 1) {
      st.x_lb(state_index::kPhi) = st.x_lb(state_index::kTheta) = -0.3;
      st.x_ub(state_index::kPhi) = st.x_ub(state_index::kTheta) = 0.3;
    }
    const int ng = k >= 1 ? o.halfplanes : 0;  // rows at k = 0 would only test x0
    st.resize_general(ng);
    const Eigen::Vector2d p_line = (static_cast<double>(k) / o.horizon) * target.head<2>();
    for (int j = 0; j < ng; ++j) {
      Eigen::Vector2d center = 0.5 * target.head<2>() + 0.05 * reach * perp;
      double radius = 0.15 * reach;
      if (j > 0) {
        center = (0.25 * j) * target.head<2>() + ((j % 2 == 0 ? 1.0 : -1.0) * 0.6 * reach) * perp;
        radius = 0.1 * reach;
      }
      Eigen::Vector2d n = p_line - center;
      n = n.norm() > 1e-9 ? n.normalized() : Eigen::Vector2d(-perp);
      // n'p >= n'center + radius  <=>  -n'p <= -(n'center + radius)
      st.G(j, state_index::kX) = -n.x();
      st.G(j, state_index::kY) = -n.y();
      st.g(j) = -(n.dot(center) + radius);
      st.soft(j) = o.soft ? 1e3 : 0.0;
    }
  }
  qp.terminal.active = o.terminal;
  qp.terminal.P = qp.stages[o.horizon].Q;
  qp.terminal.center = target;
  qp.terminal.level = 0.01;
  return qp;
}

/// A random QP of the full structure, feasible by construction around a random trajectory.
/// Sizes: ng general rows (a third soft, some violated at the reference), ne input equalities,
/// some infinite bounds, terminal ellipsoid on request.
inline ocp::OcpQp random_problem(std::uint64_t seed, int N, int ng, int ne, bool terminal) {
  Random rng(seed);
  const auto randn = [&](auto& m, double scale) {
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j) m(i, j) = scale * rng.normal();
  };
  ocp::OcpQp qp;
  qp.resize(N);
  randn(qp.x0, 1.0);
  StateVector xbar = qp.x0;
  for (int k = 0; k <= N; ++k) {
    ocp::Stage& st = qp.stages[k];
    randn(st.A, 0.15);
    st.A += StateMatrix::Identity();
    randn(st.B, 0.3);
    randn(st.b, 0.05);
    StateMatrix L;
    randn(L, 0.5);
    st.Q = L * L.transpose() / kStates;
    if (rng.uniform() < 0.3) st.Q.setZero();  // PSD, not PD
    randn(st.q, 1.0);
    InputWeightMatrix Lr;
    randn(Lr, 0.5);
    st.R = Lr * Lr.transpose() / kInputs + 0.1 * InputWeightMatrix::Identity();
    randn(st.r, 1.0);
    InputVector ubar;
    randn(ubar, 0.5);
    if (k == N) ubar.setZero();
    for (int i = 0; i < kStates && k >= 1; ++i) {
      const double u = rng.uniform();
      if (u < 0.4) st.x_lb(i) = xbar(i) - rng.uniform(0.0, 0.5);
      if (u > 0.3 && u < 0.8) st.x_ub(i) = xbar(i) + rng.uniform(0.0, 0.5);
    }
    for (int i = 0; i < kInputs && k < N; ++i) {
      const double u = rng.uniform();
      if (u < 0.6) st.u_lb(i) = ubar(i) - rng.uniform(0.0, 0.3);
      if (u > 0.4) st.u_ub(i) = ubar(i) + rng.uniform(0.0, 0.3);
    }
    st.resize_general(ng);
    for (int i = 0; i < ng; ++i) {
      for (int j = 0; j < kStates; ++j) st.G(i, j) = rng.normal();
      for (int j = 0; j < kInputs && k < N; ++j) st.D(i, j) = rng.normal();
      double value = st.G.row(i).dot(xbar);
      if (k < N) value += st.D.row(i).dot(ubar);
      const bool soft = (i % 3 == 2);
      st.soft(i) = soft ? rng.uniform(1.0, 10.0) : 0.0;
      st.g(i) = value + (soft ? rng.uniform(-0.5, 0.5) : rng.uniform(0.0, 0.5));
    }
    if (k < N) {
      st.resize_equality(ne);
      for (int i = 0; i < ne; ++i)
        for (int j = 0; j < kInputs; ++j) st.E(i, j) = rng.normal();
      st.e = st.E * ubar;
      xbar = st.A * xbar + st.B * ubar + st.b;
    }
  }
  qp.stages[N].A.setIdentity();
  qp.stages[N].B.setZero();
  qp.stages[N].b.setZero();
  qp.terminal.active = terminal;
  if (terminal) {
    StateMatrix L;
    randn(L, 1.0);
    qp.terminal.P = L * L.transpose() + StateMatrix::Identity();
    StateVector offset;
    randn(offset, 0.1);
    qp.terminal.center = xbar + offset;
    qp.terminal.level = offset.dot(qp.terminal.P * offset) + rng.uniform(0.01, 0.5);
  }
  return qp;
}

}  // namespace quadmpc::riccati_test
