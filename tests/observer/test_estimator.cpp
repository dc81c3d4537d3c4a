// The estimators behind observer.type: the Luenberger estimator is the observer it wraps, step
// for step; the ground truth returns the truth exactly.
#include <gtest/gtest.h>

#include "quadmpc/common/random.hpp"
#include "quadmpc/model/linear_model.hpp"
#include "quadmpc/observer/estimator.hpp"

namespace quadmpc::observer {
namespace {

TEST(Estimator, LuenbergerEstimatorIsTheObserverItWraps) {
  const model::DiscreteModel m = model::discretize(model::linearize_at_hover(plant::QuadrotorParams{}), 0.1,
                                                   Discretization::kZoh);
  const ObserverConfig config;
  const ObserverDesign design = design_observer(m, config.eigenvalues);
  ASSERT_TRUE(design.ok) << design.error;
  const AugmentedModel aug = augment(m);
  const auto estimator = make_estimator(config, EstimatorDesign{aug, design.L});
  LuenbergerObserver reference(aug, design.L);
  Random rng(3);
  EstimatorInput in;
  for (int k = 0; k < 50; ++k) {
    for (int i = 0; i < kStates; ++i) in.y(i) = rng.normal();
    for (int i = 0; i < kInputs; ++i) in.u_prev(i) = 0.1 * rng.normal();
    in.x_true.setConstant(1e3);  // never read by this estimator
    if (k == 0) estimator->reset(in), reference.reset(in.y);
    else estimator->update(in), reference.update(in.u_prev, in.y);
    EXPECT_EQ(estimator->state(), reference.state());
    EXPECT_EQ(estimator->disturbance(), reference.disturbance());
  }
}

TEST(Estimator, GroundTruthReturnsTheTruthAndIgnoresTheMeasurement) {
  ObserverConfig config;
  config.type = EstimatorKind::kGroundTruth;
  const auto estimator = make_estimator(config, EstimatorDesign{});
  EstimatorInput in;
  in.y.setConstant(7.0);
  in.x_true = StateVector::LinSpaced(kStates, 0.0, 1.0);
  in.d_true = DisturbanceVector(0.6, -0.5, 0.1);
  estimator->reset(in);
  EXPECT_EQ(estimator->state(), in.x_true);
  EXPECT_EQ(estimator->disturbance(), in.d_true);
  in.x_true *= 2.0;
  estimator->update(in);
  EXPECT_EQ(estimator->state(), in.x_true);
}

}  // namespace
}  // namespace quadmpc::observer
