#include "quadmpc/observer/estimator.hpp"

namespace quadmpc::observer {

template <int NX>
std::unique_ptr<BasicEstimator<NX>> make_estimator(const ObserverConfig& config, const BasicAugmentedModel<NX>& model,
                                                   const std::type_identity_t<ObserverGainMatrixN<NX>>& L) {
  switch (config.type) {
    case EstimatorKind::kGroundTruth: return std::make_unique<BasicGroundTruthEstimator<NX>>();
    case EstimatorKind::kLuenberger: break;
  }
  return std::make_unique<BasicLuenbergerEstimator<NX>>(model, L);
}
template std::unique_ptr<BasicEstimator<kPaperStates>> make_estimator(const ObserverConfig&,
                                                                      const BasicAugmentedModel<kPaperStates>&,
                                                                      const ObserverGainMatrixN<kPaperStates>&);
template std::unique_ptr<BasicEstimator<kFullStates>> make_estimator(const ObserverConfig&,
                                                                     const BasicAugmentedModel<kFullStates>&,
                                                                     const ObserverGainMatrixN<kFullStates>&);

}  // namespace quadmpc::observer
