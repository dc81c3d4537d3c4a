// The Kalman design (observer.design: kalman) against its two oracles: an independent iteration
// of the filter Riccati equation, and the error covariance of a long simulated rollout of the
// linear model with the noise the design assumes.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "quadmpc/common/random.hpp"
#include "quadmpc/observer/kalman.hpp"

namespace quadmpc::observer {
namespace {

model::DiscreteModel hover_model() {
  return model::discretize(model::linearize_at_hover(plant::QuadrotorParams{}), 0.1, Discretization::kZoh);
}
/// The 12-state model at hover with yaw 0.7 rad.
model::BasicDiscreteModel<kFullStates> full_hover_model() {
  return model::discretize(model::linearize_full_at_hover(plant::QuadrotorParams{}, 0.7), 0.1, Discretization::kZoh);
}

/// The paper's noise (0.05 m on positions, 0.001 on the rest) and the default process noise.
template <int NX = kStates>
struct PaperNoise {
  KalmanConfig k;
  ProcessCovarianceN<NX> W = process_covariance<NX>(k, 0.1);
  MeasurementCovarianceN<NX> V = measurement_covariance<NX>(0.05, 0.001);
  /// Their diagonal square roots, which turn unit normal draws into draws of w and v.
  ProcessCovarianceN<NX> w_std = W.diagonal().cwiseSqrt().asDiagonal();
  MeasurementCovarianceN<NX> v_std = V.diagonal().cwiseSqrt().asDiagonal();
};

/// Fills v with independent standard normal draws.
template <class Vector>
void draw_normal(Random& rng, Vector& v) {
  for (int i = 0; i < v.size(); ++i) v(i) = rng.normal();
}

TEST(Kalman, CovariancesAreTheDocumentedDiagonals) {
  KalmanConfig k;
  k.position_std = 3e-3;
  k.state_std = 2e-3;
  k.wind_rate = 0.3;
  const ProcessCovariance W = process_covariance(k, 0.1);
  EXPECT_TRUE(W.isDiagonal());
  EXPECT_DOUBLE_EQ(W(0, 0), 9e-6);
  EXPECT_DOUBLE_EQ(W(2, 2), 9e-6);
  EXPECT_DOUBLE_EQ(W(3, 3), 4e-6);
  EXPECT_DOUBLE_EQ(W(9, 9), 4e-6);
  EXPECT_DOUBLE_EQ(W(12, 12), 0.09 * 0.1);
  const MeasurementCovariance V = measurement_covariance(0.05, 0.0);
  EXPECT_DOUBLE_EQ(V(2, 2), 0.0025);
  EXPECT_DOUBLE_EQ(V(3, 3), kMeasurementStdFloor * kMeasurementStdFloor);  // the floor for a noise of 0
}

/// The steady Kalman design of m with the paper's noise against an independent iteration of
/// the filter Riccati equation (nx + 3 states, nx measurements).
template <int NX>
void expect_filter_riccati_fixed_point(const model::BasicDiscreteModel<NX>& m) {
  QUADMPC_MODEL_TYPES(NX);
  using W_t = ProcessCovarianceN<NX>;
  using V_t = MeasurementCovarianceN<NX>;
  const PaperNoise<NX> n;
  const W_t& W = n.W;
  const V_t& V = n.V;
  const BasicObserverDesign<NX> d = design_kalman(m, W, V);
  ASSERT_TRUE(d.ok) << d.error;
  const BasicAugmentedModel<NX> a = augment(m);
  // P_{k+1} = A P A' - A P C' (C P C' + V)^-1 C P A' + W from P_0 = W, to a fixed point.
  W_t P = W;
  for (int it = 0; it < 200000; ++it) {
    const V_t S = a.C * P * a.C.transpose() + V;
    const W_t next = a.A * P * a.A.transpose() - a.A * P * a.C.transpose() * S.ldlt().solve(a.C * P * a.A.transpose()) + W;
    const double change = (next - P).cwiseAbs().maxCoeff();
    P = 0.5 * (next + next.transpose());
    if (change < 1e-16 * std::max(1.0, P.cwiseAbs().maxCoeff())) break;
  }
  const V_t S = a.C * P * a.C.transpose() + V;
  const ObserverGainMatrix L = a.A * P * a.C.transpose() * S.inverse();
  EXPECT_LT((d.error_covariance - P).cwiseAbs().maxCoeff(), 1e-9 * P.cwiseAbs().maxCoeff());
  EXPECT_LT((d.L - L).cwiseAbs().maxCoeff(), 1e-7 * L.cwiseAbs().maxCoeff());
  // Its poles are those of the filter: eig(A - L C), all inside the unit circle.
  ASSERT_EQ(d.achieved.size(), static_cast<std::size_t>(kAugmented));
  for (const auto& z : d.achieved) EXPECT_LT(std::abs(z), 1.0);
}

TEST(Kalman, GainEqualsAnIndependentIterationOfTheFilterRiccatiEquation) {
  expect_filter_riccati_fixed_point(hover_model());
}

TEST(Kalman, FullModelGainEqualsAnIndependentIterationOfTheFilterRiccatiEquation) {
  expect_filter_riccati_fixed_point(full_hover_model());  // 15 states, 12 measurements
}

TEST(Kalman, ErrorCovarianceMatchesALongRolloutOfTheLinearModel) {
  const PaperNoise<> n;
  const model::DiscreteModel m = hover_model();
  const ObserverDesign d = design_kalman(m, n.W, n.V);
  ASSERT_TRUE(d.ok) << d.error;
  const AugmentedModel a = augment(m);
  const ProcessCovariance expected = corrected_covariance(d.error_covariance, n.V);
  // The truth: z+ = A z + w, y = C z + v (no input), w ~ N(0, W), v ~ N(0, V); the filter in the
  // loop's current-estimate form.
  Random rng(2024);
  auto draw = [&rng](auto& v) { draw_normal(rng, v); };
  AugmentedVector z = AugmentedVector::Zero(), w;
  StateVector v;
  LuenbergerObserver filter(a, d.L);
  constexpr int kBurnIn = 2000, kSteps = 200000;
  ProcessCovariance sum = ProcessCovariance::Zero();
  for (int k = 0; k < kBurnIn + kSteps; ++k) {
    draw(v);
    const StateVector y = a.C * z + n.v_std * v;
    if (k == 0) filter.reset(y);
    else filter.update(InputVector::Zero(), y);
    if (k >= kBurnIn) {
      const AugmentedVector e = filter.augmented() - z;
      sum += e * e.transpose();
    }
    draw(w);
    z = a.A * z + n.w_std * w;
  }
  const ProcessCovariance sampled = sum / kSteps;
  for (int i = 0; i < kAugmented; ++i)
    EXPECT_NEAR(sampled(i, i), expected(i, i), 0.1 * expected(i, i)) << "state " << i;
  // The figures the design promises on the paper's noise: a quiet and accurate estimate.
  EXPECT_LT(std::sqrt(expected(0, 0)), 0.01);   // position std [m]
  EXPECT_LT(std::sqrt(expected(12, 12)), 0.05);  // wind std [m/s^2]
}

TEST(Kalman, TimeVaryingGainConvergesToTheSteadyStateOne) {
  const PaperNoise<> n;
  const model::DiscreteModel m = hover_model();
  const ObserverDesign d = design_kalman(m, n.W, n.V);
  ASSERT_TRUE(d.ok) << d.error;
  const AugmentedModel a = augment(m);
  KalmanFilter filter(a, n.W, n.V, 1.0);
  filter.reset(StateVector::Zero());
  // P0 = blockdiag(V, 1 I3).
  EXPECT_TRUE((filter.covariance().topLeftCorner<kStates, kStates>() == n.V));
  EXPECT_TRUE((filter.covariance().bottomRightCorner<3, 3>() == Matrix3::Identity()));
  // The gain and covariance do not depend on the data: zero measurements suffice.
  for (int k = 0; k < 5000; ++k) filter.update(InputVector::Zero(), StateVector::Zero());
  const ObserverGainMatrix Lf = a.A.inverse() * d.L;  // the current-estimate form of the steady gain
  const ProcessCovariance P = corrected_covariance(d.error_covariance, n.V);
  EXPECT_LT((filter.gain() - Lf).cwiseAbs().maxCoeff(), 1e-6 * Lf.cwiseAbs().maxCoeff());
  EXPECT_LT((filter.covariance() - P).cwiseAbs().maxCoeff(), 1e-6 * P.cwiseAbs().maxCoeff());
}

TEST(Kalman, TimeVaryingFilterErrorHasItsCovarianceFromTheFirstStep) {
  // Many short rollouts of the linear model from a start drawn from the filter's prior: the
  // truth z0 ~ N(0, diag(1 x 10, sigma_d^2 x 3)), y0 = C z0 + v0, so the error of z_hat0 = [y0; 0]
  // is N(0, P0); after 1 and after 15 steps the sample covariance of the error must match P_k.
  const PaperNoise<> n;
  const AugmentedModel a = augment(hover_model());
  constexpr double kWindStd = 0.5;
  Random rng(77);
  auto draw = [&rng](auto& v) { draw_normal(rng, v); };
  constexpr int kRuns = 4000;
  constexpr std::array<int, 2> kChecked{1, 15};
  std::array<ProcessCovariance, 2> sum{ProcessCovariance::Zero(), ProcessCovariance::Zero()};
  std::array<ProcessCovariance, 2> predicted;
  KalmanFilter filter(a, n.W, n.V, kWindStd);
  AugmentedVector z, w;
  StateVector v;
  for (int run = 0; run < kRuns; ++run) {
    draw(z);
    z.tail<3>() *= kWindStd;
    draw(v);
    filter.reset(a.C * z + n.v_std * v);
    for (int k = 1; k <= kChecked.back(); ++k) {
      draw(w);
      z = a.A * z + n.w_std * w;
      draw(v);
      filter.update(InputVector::Zero(), a.C * z + n.v_std * v);
      for (std::size_t c = 0; c < kChecked.size(); ++c)
        if (k == kChecked[c]) {
          AugmentedVector e;
          e << filter.state() - z.head<kStates>(), filter.disturbance() - z.tail<3>();
          sum[c] += e * e.transpose();
          predicted[c] = filter.covariance();
        }
    }
  }
  for (std::size_t c = 0; c < kChecked.size(); ++c)
    for (int i = 0; i < kAugmented; ++i) {
      const double sampled = sum[c](i, i) / kRuns, expected = predicted[c](i, i);
      EXPECT_NEAR(sampled, expected, 0.1 * expected) << "step " << kChecked[c] << ", state " << i;
    }
  // The wind prior is forgotten within 15 steps: the wind error std is well below kWindStd.
  EXPECT_LT(std::sqrt(predicted[1](12, 12)), 0.2 * kWindStd);
}

}  // namespace
}  // namespace quadmpc::observer
