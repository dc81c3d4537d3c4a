#pragma once
// The estimator as a component chosen by name (observer.type): what the controller believes the
// model state and the wind are, from the measurements (or, for the baseline, from the truth).
#include <memory>
#include <type_traits>

#include "quadmpc/common/types.hpp"
#include "quadmpc/observer/kalman.hpp"
#include "quadmpc/observer/luenberger.hpp"
#include "quadmpc/observer/observer_config.hpp"

namespace quadmpc::observer {

/// What an estimator may read at one control step.
template <int NX>
struct BasicEstimatorInput {
  QUADMPC_MODEL_TYPES(NX);
  StateVector y = StateVector::Zero();              ///< noisy measurement of the 10 model states
  InputVector u_prev = InputVector::Zero();         ///< input deviation applied over the last period [N]
  StateVector x_true = StateVector::Zero();         ///< the true model state (ground truth only)
  DisturbanceVector d_true = DisturbanceVector::Zero();  ///< the true wind [m/s^2] (ground truth only)
};
using EstimatorInput = BasicEstimatorInput<kStates>;

/// An estimator of the model state and the wind. reset() takes the first step's input, update()
/// every later one's.
template <int NX>
class BasicEstimator {
 public:
  QUADMPC_MODEL_TYPES(NX);
  using EstimatorInput = BasicEstimatorInput<NX>;
  virtual ~BasicEstimator() = default;
  virtual void reset(const EstimatorInput& in) = 0;
  virtual void update(const EstimatorInput& in) = 0;
  virtual StateVector state() const = 0;
  virtual DisturbanceVector disturbance() const = 0;
};
using Estimator = BasicEstimator<kStates>;

/// The Luenberger observer of state and wind on the augmented model (the paper's).
template <int NX>
class BasicLuenbergerEstimator final : public BasicEstimator<NX> {
 public:
  QUADMPC_MODEL_TYPES(NX);
  using EstimatorInput = BasicEstimatorInput<NX>;
  BasicLuenbergerEstimator(const BasicAugmentedModel<NX>& model, const ObserverGainMatrix& L) : observer_(model, L) {}
  void reset(const EstimatorInput& in) override { observer_.reset(in.y); }
  void update(const EstimatorInput& in) override { observer_.update(in.u_prev, in.y); }
  StateVector state() const override { return observer_.state(); }
  DisturbanceVector disturbance() const override { return observer_.disturbance(); }

 private:
  BasicLuenbergerObserver<NX> observer_;
};
using LuenbergerEstimator = BasicLuenbergerEstimator<kStates>;

/// The Kalman filter with its gain recomputed each step (observer.kalman.gain: time_varying).
template <int NX>
class BasicKalmanEstimator final : public BasicEstimator<NX> {
 public:
  QUADMPC_MODEL_TYPES(NX);
  using EstimatorInput = BasicEstimatorInput<NX>;
  BasicKalmanEstimator(const BasicAugmentedModel<NX>& model, const ProcessCovarianceN<NX>& W,
                       const MeasurementCovarianceN<NX>& V, double initial_wind_std)
      : filter_(model, W, V, initial_wind_std) {}
  void reset(const EstimatorInput& in) override { filter_.reset(in.y); }
  void update(const EstimatorInput& in) override { filter_.update(in.u_prev, in.y); }
  StateVector state() const override { return filter_.state(); }
  DisturbanceVector disturbance() const override { return filter_.disturbance(); }

 private:
  BasicKalmanFilter<NX> filter_;
};
using KalmanEstimator = BasicKalmanEstimator<kStates>;

/// The true model state and the true wind: the baseline every estimator is compared with.
template <int NX>
class BasicGroundTruthEstimator final : public BasicEstimator<NX> {
 public:
  QUADMPC_MODEL_TYPES(NX);
  using EstimatorInput = BasicEstimatorInput<NX>;
  void reset(const EstimatorInput& in) override { update(in); }
  void update(const EstimatorInput& in) override { x_ = in.x_true, d_ = in.d_true; }
  StateVector state() const override { return x_; }
  DisturbanceVector disturbance() const override { return d_; }

 private:
  StateVector x_ = StateVector::Zero();
  DisturbanceVector d_ = DisturbanceVector::Zero();
};
using GroundTruthEstimator = BasicGroundTruthEstimator<kStates>;

/// What the estimators are built from: the augmented model, the designed gain, and the
/// covariances of the Kalman design (observer/kalman.hpp).
template <int NX>
struct BasicEstimatorDesign {
  BasicAugmentedModel<NX> model;
  ObserverGainMatrixN<NX> L = ObserverGainMatrixN<NX>::Zero();
  ProcessCovarianceN<NX> W = ProcessCovarianceN<NX>::Zero();
  MeasurementCovarianceN<NX> V = MeasurementCovarianceN<NX>::Zero();
};
using EstimatorDesign = BasicEstimatorDesign<kStates>;

/// The estimator observer.type (and, for the Kalman design, observer.kalman.gain) names: the
/// Luenberger observer with the designed gain L, the time-varying Kalman filter, or the truth.
template <int NX>
std::unique_ptr<BasicEstimator<NX>> make_estimator(const ObserverConfig& config, const BasicEstimatorDesign<NX>& design);

}  // namespace quadmpc::observer
