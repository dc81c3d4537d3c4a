#include <gtest/gtest.h>

#include <limits>

#include "quadmpc/design/riccati.hpp"
#include "quadmpc/model/linear_model.hpp"
#include "quadmpc/mpc/mpc_controller.hpp"
#include "mpc/mpc_test_models.hpp"

using namespace quadmpc;

namespace {
using test::hover_mpc_model;
mpc::MpcModel paper_mpc_model() { return hover_mpc_model<kStates>(); }
}  // namespace

TEST(MpcController, UnconstrainedStage2EqualsLqr) {
  // With the DARE terminal cost, the unconstrained finite-horizon problem is the infinite-horizon
  // LQR: its first input is u_r - K (x - x_r) exactly.
  for (bool yaw_equality : {false, true}) {
    mpc::MpcModel mm = paper_mpc_model();
    mm.u_lb.setConstant(-1e3);
    mm.u_ub.setConstant(1e3);
    mm.zero_yaw_torque = yaw_equality;
    mpc::MpcController c(mm, SolverKind::kIpopt, solvers::SolverSettings{});
    mpc::ControlInput in;
    in.x_hat << 0.3, -0.2, 0.1, 0.05, 0.0, 0.0, 0.01, -0.02, 0.0, 0.0;
    in.x_r.head<3>() = Vector3(1.0, 0.5, 1.0);
    in.stage2 = true;
    in.terminal_level = 0.0;  // set inactive: unconstrained
    const auto out = c.step(in);
    ASSERT_EQ(out.source, mpc::InputSource::kOptimal);
    const InputVector lqr = in.u_r - mm.K * (in.x_hat - in.x_r);
    if (!yaw_equality) {
      EXPECT_LT((out.u - lqr).norm(), 1e-6 * (1 + lqr.norm())) << out.u.transpose() << " vs " << lqr.transpose();
    } else {
      // LQR's yaw torque is zero by symmetry of this model, so the equality does not bind.
      EXPECT_NEAR(InputVector(1, -1, 1, -1).dot(lqr), 0.0, 1e-9);
      EXPECT_LT((out.u - lqr).norm(), 1e-6 * (1 + lqr.norm()));
    }
  }
}

TEST(MpcController, FullModelUnconstrainedStage2EqualsLqr) {
  // The 12-state model (yaw 0.7 rad, no yaw-torque equality), with a yaw error: the first input
  // is u_r - K (x - x_r) with the DARE gain, from both backends.
  const double yaw = 0.7;
  mpc::BasicMpcModel<kFullStates> mm = hover_mpc_model<kFullStates>(yaw);
  mm.u_lb.setConstant(-1e3);
  mm.u_ub.setConstant(1e3);
  mm.zero_yaw_torque = false;
  for (const SolverKind kind : {SolverKind::kIpopt, SolverKind::kRiccati}) {
    mpc::BasicMpcController<kFullStates> c(mm, kind, solvers::SolverSettings{});
    mpc::BasicControlInput<kFullStates> in;
    in.x_hat << 0.3, -0.2, 0.1, 0.05, 0.0, 0.0, 0.01, -0.02, 0.0, 0.0, yaw + 0.1, 0.02;
    in.x_r.head<3>() = Vector3(1.0, 0.5, 1.0);
    in.x_r(state_index::kPsi) = yaw;
    in.stage2 = true;
    in.terminal_level = 0.0;  // set inactive: unconstrained
    const auto out = c.step(in);
    ASSERT_EQ(out.source, mpc::InputSource::kOptimal) << enum_name(kind);
    const InputVector lqr = in.u_r - mm.K * (in.x_hat - in.x_r);
    EXPECT_GT(std::abs(mpc::yaw_torque_row().dot(lqr)), 1e-3);  // the yaw error asks for a yaw torque
    EXPECT_LT((out.u - lqr).norm(), 1e-6 * (1 + lqr.norm())) << enum_name(kind) << ": " << out.u.transpose()
                                                             << " vs " << lqr.transpose();
  }
}

TEST(MpcController, BuildsSoftHalfplanesOnPredictedPositionsOnly) {
  mpc::MpcModel mm = paper_mpc_model();
  mpc::MpcController c(mm, SolverKind::kIpopt, solvers::SolverSettings{});
  obstacles::FreeRegion region;
  region.push_back({Eigen::Vector2d(1.0, 0.0), 2.0, 0});
  mpc::ControlInput in;
  in.regions = obstacles::HorizonRegions(&region);
  ocp::OcpQp qp;
  c.build(in, qp);
  ASSERT_EQ(qp.horizon, mm.stage1_horizon);
  EXPECT_EQ(qp.stages[0].num_general(), 0);
  for (int k = 1; k <= qp.horizon; ++k) {
    ASSERT_EQ(qp.stages[k].num_general(), 1);
    EXPECT_EQ(qp.stages[k].G(0, 0), -1.0);
    EXPECT_EQ(qp.stages[k].g(0), -2.0);
    EXPECT_GT(qp.stages[k].soft(0), 0.0);
  }
  EXPECT_FALSE(qp.terminal.active);
}

TEST(MpcController, HalfplaneHoldsAndFailingSolveFallsBack) {
  mpc::MpcModel mm = paper_mpc_model();
  mpc::MpcController c(mm, SolverKind::kIpopt, solvers::SolverSettings{});
  obstacles::FreeRegion region;
  region.push_back({Eigen::Vector2d(-1.0, 0.0), -0.5, 0});  // x <= 0.5
  mpc::ControlInput in;
  in.regions = obstacles::HorizonRegions(&region);
  in.x_r.head<3>() = Vector3(3.0, 0.0, 0.0);  // target beyond the halfplane
  const auto out = c.step(in);
  ASSERT_EQ(out.source, mpc::InputSource::kOptimal);
  for (const auto& x : c.last_solution().x) EXPECT_LE(x(0), 0.5 + 1e-6);  // exact penalty: holds
  // A solver that always fails: shifted plan first, then LQR, and always a finite input.
  solvers::SolverSettings one;
  one.max_iterations = 0;
  c.set_solver(solvers::make_solver(SolverKind::kIpopt, one));
  const auto f1 = c.step(in);
  EXPECT_EQ(f1.source, mpc::InputSource::kShiftedPlan);
  EXPECT_TRUE(f1.u.allFinite());
  mpc::ControlOutput f;
  for (int i = 0; i < 12; ++i) f = c.step(in);
  EXPECT_EQ(f.source, mpc::InputSource::kLqr);
  EXPECT_TRUE(f.u.allFinite());
  EXPECT_TRUE(((f.u - mm.u_ub).array() <= 1e-12).all());
}

TEST(MpcController, InvalidProblemIsAFailedSolveNotACrash) {
  // A NaN estimate makes the QP ill-formed: the solver reports SolveError::kInvalidProblem (no
  // status of a solve), and the controller falls back like for any failed solve.
  mpc::MpcModel mm = paper_mpc_model();
  mpc::MpcController c(mm, SolverKind::kRiccati, solvers::SolverSettings{});
  mpc::ControlInput in;
  in.x_hat(0) = std::numeric_limits<double>::quiet_NaN();
  mpc::ControlOutput out;
  ASSERT_NO_THROW(out = c.step(in));
  EXPECT_EQ(out.result.error, solvers::SolveError::kInvalidProblem) << out.result.detail;
  EXPECT_FALSE(out.result.ok());
  EXPECT_GE(out.failed_solves, 1);
  EXPECT_EQ(out.source, mpc::InputSource::kLqr);
  EXPECT_TRUE(out.u.allFinite());
}
