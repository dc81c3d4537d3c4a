#pragma once
// The observer.* keys: how the observer gain of state and wind is designed.
#include <complex>
#include <vector>

#include "quadmpc/common/fields.hpp"
#include "quadmpc/common/types.hpp"

namespace quadmpc {

/// Which estimator the loop runs (observer.type).
enum class EstimatorKind {
  kLuenberger,   ///< the Luenberger observer of state and wind (the paper's)
  kGroundTruth,  ///< the true model state and wind: the baseline for comparing estimators
};

template <>
struct EnumNames<EstimatorKind> {
  static constexpr std::array<std::pair<std::string_view, EstimatorKind>, 2> kNames{
      {{"luenberger", EstimatorKind::kLuenberger}, {"ground_truth", EstimatorKind::kGroundTruth}}};
};

/// How the observer gain is chosen among those that place the eigenvalues.
enum class ObserverDesignMethod {
  kPlace,      ///< SLICOT SB01BD multi-input placement on the dual (the paper's `place`)
  kDecoupled,  ///< per-axis structure: the wind estimate corrects from velocity innovations only
};

template <>
struct EnumNames<ObserverDesignMethod> {
  static constexpr std::array<std::pair<std::string_view, ObserverDesignMethod>, 2> kNames{
      {{"place", ObserverDesignMethod::kPlace}, {"decoupled", ObserverDesignMethod::kDecoupled}}};
};

struct ObserverConfig {
  EstimatorKind type = EstimatorKind::kLuenberger;
  ObserverDesignMethod design = ObserverDesignMethod::kPlace;
  /// 13 desired eigenvalues of A_aug - L C_aug (paper's values); complex ones in conjugate pairs.
  std::vector<std::complex<double>> eigenvalues{-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3,
                                                0.3,  0.6,  0.6,  -0.05, -0.05, -0.05};

  /// The observer.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& o) {
    a.choice("type", o.type,
             {.doc = "the estimator: `luenberger` (the observer of state and wind designed below, the paper's) or "
                     "`ground_truth` (the true model state and wind: the baseline to compare estimators with)"});
    a.poles("eigenvalues", o.eigenvalues,
            {.doc = "poles of A_aug - L C_aug; each entry is a number (real) or `[re, im]`",
             .note = "each abs(lambda) < 1; a complex entry must be followed immediately by its conjugate",
             .items = kAugmented});
    a.choice("design", o.design,
             {.doc = "how the gain is chosen: SLICOT SB01BD on the dual (`place`, like the paper), or the "
                     "per-axis gain whose wind estimate uses velocity innovations only (`decoupled`, see "
                     "docs/model.md)",
              .note = "`decoupled`: at most 3 complex pairs"});
  }
};

}  // namespace quadmpc
