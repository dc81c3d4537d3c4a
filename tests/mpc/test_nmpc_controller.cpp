// The nonlinear MPC by real-time iteration: at hover its QP is the linear MPC's, and its SQP
// iterated to convergence satisfies the nonlinear dynamics along the whole horizon.
#include <gtest/gtest.h>

#include "quadmpc/mpc/nmpc_controller.hpp"
#include "mpc/mpc_test_models.hpp"
#include "support/count_mallocs.hpp"

using namespace quadmpc;

namespace {

constexpr int NX = kFullStates;
using State = StateVectorN<NX>;

plant::QuadrotorParams params() { return plant::QuadrotorParams::from(VehicleParams{}, 9.81); }

/// The full model's MPC data at yaw `yaw` [rad] (mpc_test_models.hpp) with the tilt bound 0.9 rad
/// and no yaw-torque equality.
mpc::BasicMpcModel<NX> full_mpc_model(double yaw) {
  mpc::BasicMpcModel<NX> mm = test::hover_mpc_model<NX>(yaw);
  mm.x_lb(state_index::kPhi) = mm.x_lb(state_index::kTheta) = -0.9;
  mm.x_ub(state_index::kPhi) = mm.x_ub(state_index::kTheta) = 0.9;
  mm.zero_yaw_torque = false;
  return mm;
}

mpc::NmpcSettings nmpc_settings(int iterations, int substeps = 2) {
  return mpc::NmpcSettings{params(), 0.1, substeps, iterations};
}

std::unique_ptr<mpc::NmpcController> make_nmpc(const mpc::BasicMpcModel<NX>& mm, const mpc::NmpcSettings& s) {
  solvers::SolverSettings settings;
  return std::make_unique<mpc::NmpcController>(mm, s, solvers::make_solver<NX>(SolverKind::kRiccati, settings), settings);
}

}  // namespace

TEST(NmpcController, FirstQpAtHoverIsTheLinearMpcsQp) {
  // Hovering at the target, no wind, no obstacles: the rollout stays at hover and RK4 linearised
  // at hover is the zero-order hold (tests/model), so the QP is the linear MPC's to rounding.
  const double yaw = 0.7;
  const auto mm = full_mpc_model(yaw);
  for (bool stage2 : {false, true}) {
    mpc::BasicMpcController<NX> linear(mm, SolverKind::kRiccati, solvers::SolverSettings{});
    const auto nonlinear = make_nmpc(mm, nmpc_settings(1));
    mpc::BasicControlInput<NX> in;
    in.x_hat.head<3>() = Vector3(1.0, 0.5, 1.0);
    in.x_hat(state_index::kPsi) = yaw;
    in.x_r = in.x_hat;
    in.stage2 = stage2;
    in.terminal_level = 0.01;
    const auto out_l = linear.step(in);
    const auto out_n = nonlinear->step(in);
    ASSERT_EQ(out_l.source, mpc::InputSource::kOptimal);
    ASSERT_EQ(out_n.source, mpc::InputSource::kOptimal);
    const auto& ql = *linear.last_qp();
    const auto& qn = *nonlinear->last_qp();
    ASSERT_EQ(ql.horizon, qn.horizon);
    EXPECT_EQ(qn.horizon, stage2 ? mm.stage2_horizon : mm.stage1_horizon);
    EXPECT_EQ(qn.terminal.active, stage2);
    for (int k = 0; k < ql.horizon; ++k) {
      const auto& a = ql.stages[static_cast<std::size_t>(k)];
      const auto& b = qn.stages[static_cast<std::size_t>(k)];
      EXPECT_LT((a.A - b.A).cwiseAbs().maxCoeff(), 1e-12) << k;
      EXPECT_LT((a.B - b.B).cwiseAbs().maxCoeff(), 1e-12) << k;
      EXPECT_LT((a.b - b.b).cwiseAbs().maxCoeff(), 1e-12) << k;
      EXPECT_EQ(a.Q, b.Q);
      EXPECT_EQ(a.q, b.q);
      EXPECT_EQ(a.R, b.R);
      EXPECT_EQ(a.num_general(), b.num_general());
    }
    EXPECT_LT((out_l.u - out_n.u).cwiseAbs().maxCoeff(), 1e-9) << stage2;
  }
}

TEST(NmpcController, SqpIteratedToConvergenceSatisfiesTheNonlinearDynamics) {
  // Far from hover (a tilted, spinning start against a strong wind), twenty Gauss-Newton
  // iterations in one step: the plan is dynamically consistent with phi, which one RTI QP
  // (dynamics linearised about the LQR rollout) is not.
  const auto mm = full_mpc_model(0.0);
  mpc::BasicControlInput<NX> in;
  in.x_hat << 0.5, -0.3, 1.2, 0.8, -0.6, 0.2, 0.35, -0.3, 0.5, -0.4, 0.2, 0.3;
  in.d_hat = DisturbanceVector(0.0, 6.0, 0.0);
  const model::HoverTrim trim = model::hover_trim(params(), 0.0, in.d_hat);
  in.x_r.head<3>() = Vector3(2.0, 1.0, 1.5);
  in.x_r(state_index::kPhi) = trim.phi;
  in.x_r(state_index::kTheta) = trim.theta;
  in.u_r = trim.u;
  in.stage2 = true;
  in.terminal_level = 0.0;
  const model::NonlinearModel phi(params(), 0.1, 2);
  const auto defect = [&](const ocp::BasicOcpSolution<NX>& s) {
    double worst = 0.0;
    for (std::size_t k = 0; k + 1 < s.x.size(); ++k)
      worst = std::max(worst, (s.x[k + 1] - phi.step(s.x[k], s.u[k], in.d_hat)).cwiseAbs().maxCoeff());
    return worst;
  };
  const auto rti = make_nmpc(mm, nmpc_settings(1));
  ASSERT_EQ(rti->step(in).source, mpc::InputSource::kOptimal);
  const double rti_defect = defect(rti->last_solution());
  const auto sqp = make_nmpc(mm, nmpc_settings(20));
  const auto out = sqp->step(in);
  ASSERT_EQ(out.source, mpc::InputSource::kOptimal);
  EXPECT_GT(rti_defect, 1e-3);
  EXPECT_LT(defect(sqp->last_solution()), 1e-9) << "one RTI QP: " << rti_defect;
  EXPECT_EQ(sqp->last_solution().x[0], in.x_hat);
}

TEST(NmpcController, RealTimeIterationStepsDoNotAllocate) {
  // The RTI's hot loop: relinearising 30 stages (dense A_k) and the riccati solve, with soft
  // halfplanes and the terminal set, warm-started from the shifted plan. After the first steps
  // have sized every buffer, a step allocates nothing.
#if !QUADMPC_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer";
#else
  const auto mm = full_mpc_model(0.0);
  const auto c = make_nmpc(mm, nmpc_settings(2));
  obstacles::FreeRegion region;
  region.push_back({Eigen::Vector2d(0.0, 1.0), -0.4, 0});  // y >= -0.4 m
  mpc::BasicControlInput<NX> in;
  in.d_hat = DisturbanceVector(0.0, 3.0, 0.0);
  const model::HoverTrim trim = model::hover_trim(params(), 0.0, in.d_hat);
  in.x_r.head<3>() = Vector3(2.0, 0.0, 1.5);
  in.x_r(state_index::kPhi) = trim.phi;
  in.u_r = trim.u;
  in.regions = obstacles::HorizonRegions(&region);
  in.stage2 = true;
  in.terminal_level = 0.05;
  const model::NonlinearModel plant(params(), 0.1, 4);
  State x = State::Zero();
  x.head<3>() = Vector3(0.0, 0.0, 1.0);
  const auto fly = [&](int steps) {
    for (int k = 0; k < steps; ++k) {
      in.x_hat = x;
      const auto out = c->step(in);
      x = plant.step(x, out.u, in.d_hat);
    }
  };
  fly(5);
  long count = 0;
  {
    CountMallocs counter;
    fly(20);
    count = counter.count();
  }
  EXPECT_EQ(count, 0);
  EXPECT_LT((x.head<3>() - in.x_r.head<3>()).norm(), 2.0);  // it flew towards the target
#endif
}
