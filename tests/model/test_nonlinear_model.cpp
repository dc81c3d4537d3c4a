// The nonlinear MPC's discrete model: the plant's RK4 in the full model's state order, its AD
// sensitivities against finite differences, its hover linearisation against the zero-order hold
// of the linear model, and the hover trim under wind.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadmpc/model/linear_model.hpp"
#include "quadmpc/model/nonlinear_model.hpp"

using namespace quadmpc;
using namespace quadmpc::model;

namespace {

plant::QuadrotorParams params() { return plant::QuadrotorParams::from(VehicleParams{}, 9.81); }

using State = NonlinearModel::State;

State random_state(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> U(-spread, spread);
  State s;
  for (int i = 0; i < kFullStates; ++i) s(i) = U(rng);
  s.head<3>() *= 5.0;  // positions anywhere [m]
  return s;
}

}  // namespace

TEST(NonlinearModel, StepIsThePlantsRk4InTheModelsStateOrder) {
  const auto prm = params();
  const NonlinearModel m(prm, 0.1, 3);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const State s = random_state(rng, 0.7);
    const InputVector u(0.3, -0.2, 0.1, -0.4);
    const DisturbanceVector d(0.5, -0.3, 0.2);
    PlantState x;
    for (int i = 0; i < kFullStates; ++i) x(ModelStates<kFullStates>::plant_index[i]) = s(i);
    const PlantState xn = plant::simulate_period(prm, x, u + InputVector::Constant(prm.hover_force()), Vector3(d), 0.1, 3);
    const State expected = plant_to_model<kFullStates>(xn);
    EXPECT_EQ(m.step(s, u, d), expected) << trial;
  }
}

TEST(NonlinearModel, SensitivitiesMatchFiniteDifferences) {
  const auto prm = params();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int substeps : {1, 4}) {
    const NonlinearModel m(prm, 0.1, substeps);
    for (int trial = 0; trial < 8; ++trial) {
      const State s = random_state(rng, trial == 0 ? 0.0 : 0.9);  // hover, then far from it
      InputVector u;
      for (int i = 0; i < kInputs; ++i) u(i) = trial == 0 ? 0.0 : U(rng);
      const DisturbanceVector d(U(rng), U(rng), U(rng));
      NonlinearModel::StateJacobian A;
      NonlinearModel::InputJacobian B;
      const State next = m.linearize(s, u, d, A, B);
      EXPECT_LT((next - m.step(s, u, d)).cwiseAbs().maxCoeff(), 1e-13) << trial;
      const double h = 1e-6;
      for (int j = 0; j < kFullStates; ++j) {
        State sp = s, sm = s;
        sp(j) += h;
        sm(j) -= h;
        const State col = (m.step(sp, u, d) - m.step(sm, u, d)) / (2 * h);
        EXPECT_LT((A.col(j) - col).cwiseAbs().maxCoeff(), 1e-7 * (1.0 + col.cwiseAbs().maxCoeff()))
            << "substeps " << substeps << " trial " << trial << " state " << j;
      }
      for (int j = 0; j < kInputs; ++j) {
        InputVector up = u, um = u;
        up(j) += h;
        um(j) -= h;
        const State col = (m.step(s, up, d) - m.step(s, um, d)) / (2 * h);
        EXPECT_LT((B.col(j) - col).cwiseAbs().maxCoeff(), 1e-7 * (1.0 + col.cwiseAbs().maxCoeff()))
            << "substeps " << substeps << " trial " << trial << " input " << j;
      }
    }
  }
}

// At hover the Jacobian is a nilpotent chain (rate -> angle -> velocity -> position: A^4 = 0), so
// RK4's degree-4 polynomial in A h is the whole exponential series: one RK4 step linearised at
// hover is the exact zero-order hold of the linear model, input and wind columns included.
TEST(NonlinearModel, HoverLinearisationIsTheZeroOrderHoldOfTheFullModel) {
  const auto prm = params();
  for (double yaw : {0.0, 0.7}) {
    const auto dm = discretize(linearize_full_at_hover(prm, yaw), 0.1, Discretization::kZoh);
    for (int substeps : {1, 5}) {
      const NonlinearModel m(prm, 0.1, substeps);
      State s = State::Zero();
      s.head<3>() = Vector3(1.0, -2.0, 3.0);
      s(state_index::kPsi) = yaw;
      NonlinearModel::StateJacobian A;
      NonlinearModel::InputJacobian B;
      const State next = m.linearize(s, InputVector::Zero(), DisturbanceVector::Zero(), A, B);
      EXPECT_LT((next - s).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LT((A - dm.A).cwiseAbs().maxCoeff(), 1e-12) << yaw << " " << substeps;
      EXPECT_LT((B - dm.B).cwiseAbs().maxCoeff(), 1e-12) << yaw << " " << substeps;
      // The wind enters affinely at hover: phi(s, 0, d) - s = B_d d.
      const DisturbanceVector d(0.3, -0.2, 0.1);
      EXPECT_LT((m.step(s, InputVector::Zero(), d) - s - dm.Bd * d).cwiseAbs().maxCoeff(), 1e-13);
    }
  }
}

TEST(NonlinearModel, HoverTrimIsAtRestUnderItsWind) {
  const auto prm = params();
  const NonlinearModel m(prm, 0.1, 2);
  for (const DisturbanceVector& d : {DisturbanceVector(0.0, 0.0, 0.0), DisturbanceVector(0.0, 9.0, 0.0),
                                    DisturbanceVector(-3.0, 2.0, 1.5), DisturbanceVector(6.0, 0.0, -2.0)}) {
    for (double yaw : {0.0, -1.1, 2.5}) {
      const HoverTrim t = hover_trim(prm, yaw, d);
      State s = State::Zero();
      s.head<3>() = Vector3(2.0, 1.0, 1.5);
      s(state_index::kPhi) = t.phi;
      s(state_index::kTheta) = t.theta;
      s(state_index::kPsi) = yaw;
      EXPECT_LT((m.step(s, t.u, d) - s).cwiseAbs().maxCoeff(), 1e-12) << d.transpose() << " yaw " << yaw;
    }
  }
  // The cross wind of 9 m/s^2 needs atan(9 / 9.81) of roll and sqrt(9^2 + 9.81^2) / 9.81 of the weight.
  const HoverTrim t = hover_trim(prm, 0.0, DisturbanceVector(0.0, 9.0, 0.0));
  EXPECT_NEAR(t.phi, std::atan(9.0 / 9.81), 1e-12);
  EXPECT_NEAR(t.theta, 0.0, 1e-12);
  EXPECT_NEAR(4.0 * (t.u(0) + prm.hover_force()), prm.mass * std::hypot(9.0, 9.81), 1e-12);
}
