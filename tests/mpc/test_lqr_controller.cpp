// The lqr controller (controller.type: lqr) is the MPC's LQR fallback law as a controller.
#include <gtest/gtest.h>

#include "quadmpc/common/random.hpp"
#include "quadmpc/mpc/controller.hpp"

namespace quadmpc::mpc {
namespace {

MpcModel small_model() {
  MpcModel m;
  m.A.setIdentity();
  m.B.setZero();
  m.Bd.setZero();
  m.Q.setIdentity();
  m.R.setIdentity();
  m.P.setIdentity();
  Random rng(9);
  for (int i = 0; i < kInputs; ++i)
    for (int j = 0; j < kStates; ++j) m.K(i, j) = rng.normal();
  m.x_lb.setConstant(-1.0);
  m.x_ub.setConstant(1.0);
  m.u_lb.setConstant(-1.1);
  m.u_ub.setConstant(1.1);
  return m;
}

TEST(LqrController, AppliesTheClippedYawFreeLqrLawAboutTheTarget) {
  const MpcModel m = small_model();
  const auto controller = make_controller(ControllerKind::kLqr, m, nullptr, solvers::SolverSettings{});
  Random rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    ControlInput in;
    for (int i = 0; i < kStates; ++i) in.x_hat(i) = 0.3 * rng.normal(), in.x_r(i) = 0.3 * rng.normal();
    for (int i = 0; i < kInputs; ++i) in.u_r(i) = 0.2 * rng.normal();
    const ControlOutput out = controller->step(in);
    // By hand: u_r - K e, yaw torque projected out, then clipped.
    InputVector u = in.u_r - m.K * (in.x_hat - in.x_r);
    const InputVector e = yaw_torque_row();
    u -= e * (e.dot(u) / 4.0);
    u = u.cwiseMax(m.u_lb).cwiseMin(m.u_ub);
    EXPECT_TRUE(out.u.isApprox(u, 1e-14)) << out.u.transpose() << " vs " << u.transpose();
    EXPECT_EQ(out.source, InputSource::kLqr);
    EXPECT_FALSE(out.fallback);  // its own law, not a fallback
    EXPECT_FALSE(out.solved_qp);
    EXPECT_EQ(out.result.iterations, 0);
    EXPECT_EQ(controller->last_qp(), nullptr);
  }
}

}  // namespace
}  // namespace quadmpc::mpc
