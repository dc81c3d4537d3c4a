#pragma once
// The MPC data of the hover models for the controller tests (tests/mpc).
#include <gtest/gtest.h>

#include "quadmpc/design/riccati.hpp"
#include "quadmpc/model/linear_model.hpp"
#include "quadmpc/mpc/controller.hpp"

namespace quadmpc::test {

/// The MPC data of the NX-state hover model (the full one at the yaw `yaw` [rad]), with Q = I,
/// R = 0.02 I and the DARE terminal cost and gain.
template <int NX = kStates>
inline mpc::BasicMpcModel<NX> hover_mpc_model(double yaw = 0.0) {
  QUADMPC_MODEL_TYPES(NX);
  const auto prm = plant::QuadrotorParams::from(VehicleParams{}, 9.81);
  model::BasicDiscreteModel<NX> m;
  if constexpr (NX == kFullStates) m = model::discretize(model::linearize_full_at_hover(prm, yaw), 0.1, Discretization::kZoh);
  else m = model::discretize(model::linearize_at_hover(prm), 0.1, Discretization::kZoh);
  mpc::BasicMpcModel<NX> mm;
  mm.A = m.A;
  mm.B = m.B;
  mm.Bd = m.Bd;
  mm.Q = StateMatrix::Identity();
  mm.R = 0.02 * InputWeightMatrix::Identity();
  const auto dare = design::solve_dare<NX>(mm.A, mm.B, mm.Q, mm.R);
  EXPECT_TRUE(dare.ok);
  mm.P = dare.P;
  mm.K = dare.K;
  mm.x_lb = StateVector::Constant(-ocp::kInf);
  mm.x_ub = StateVector::Constant(ocp::kInf);
  mm.u_lb = InputVector::Constant(-prm.hover_force());
  mm.u_ub = InputVector::Constant(prm.hover_force());
  return mm;
}

}  // namespace quadmpc::test
