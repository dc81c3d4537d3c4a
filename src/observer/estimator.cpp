#include "quadmpc/observer/estimator.hpp"

namespace quadmpc::observer {

std::unique_ptr<Estimator> make_estimator(const ObserverConfig& config, const EstimatorDesign& design) {
  switch (config.type) {
    case EstimatorKind::kGroundTruth: return std::make_unique<GroundTruthEstimator>();
    case EstimatorKind::kLuenberger: break;
  }
  if (config.design == ObserverDesignMethod::kKalman && config.kalman.gain == KalmanGain::kTimeVarying)
    return std::make_unique<KalmanEstimator>(design.model, design.W, design.V, config.kalman.initial_wind_std);
  return std::make_unique<LuenbergerEstimator>(design.model, design.L);
}

}  // namespace quadmpc::observer
