#include "quadmpc/observer/estimator.hpp"

namespace quadmpc::observer {

template <int NX>
std::unique_ptr<BasicEstimator<NX>> make_estimator(const ObserverConfig& config, const BasicEstimatorDesign<NX>& design) {
  switch (config.type) {
    case EstimatorKind::kGroundTruth: return std::make_unique<BasicGroundTruthEstimator<NX>>();
    case EstimatorKind::kLuenberger: break;
  }
  if (config.design == ObserverDesignMethod::kKalman && config.kalman.gain == KalmanGain::kTimeVarying)
    return std::make_unique<BasicKalmanEstimator<NX>>(design.model, design.W, design.V, config.kalman.initial_wind_std);
  return std::make_unique<BasicLuenbergerEstimator<NX>>(design.model, design.L);
}
template std::unique_ptr<BasicEstimator<kPaperStates>> make_estimator(const ObserverConfig&,
                                                                      const BasicEstimatorDesign<kPaperStates>&);
template std::unique_ptr<BasicEstimator<kFullStates>> make_estimator(const ObserverConfig&,
                                                                     const BasicEstimatorDesign<kFullStates>&);

}  // namespace quadmpc::observer
