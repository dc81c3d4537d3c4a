#include "quadmpc/observer/estimator.hpp"

namespace quadmpc::observer {

std::unique_ptr<Estimator> make_estimator(const ObserverConfig& config, const AugmentedModel& model,
                                          const ObserverGainMatrix& L) {
  switch (config.type) {
    case EstimatorKind::kGroundTruth: return std::make_unique<GroundTruthEstimator>();
    case EstimatorKind::kLuenberger: break;
  }
  return std::make_unique<LuenbergerEstimator>(model, L);
}

}  // namespace quadmpc::observer
