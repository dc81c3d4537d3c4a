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
  kKalman,     ///< the steady-state Kalman filter of the augmented model (the eigenvalues are unused)
};

template <>
struct EnumNames<ObserverDesignMethod> {
  static constexpr std::array<std::pair<std::string_view, ObserverDesignMethod>, 3> kNames{
      {{"place", ObserverDesignMethod::kPlace}, {"decoupled", ObserverDesignMethod::kDecoupled},
       {"kalman", ObserverDesignMethod::kKalman}}};
};

/// Which gain the Kalman filter runs with (observer.kalman.gain).
enum class KalmanGain {
  kSteadyState,  ///< the steady-state gain from the filter Riccati equation at every step
  kTimeVarying,  ///< the gain of each step from the propagated covariance, from the initial one
};

template <>
struct EnumNames<KalmanGain> {
  static constexpr std::array<std::pair<std::string_view, KalmanGain>, 2> kNames{
      {{"steady_state", KalmanGain::kSteadyState}, {"time_varying", KalmanGain::kTimeVarying}}};
};

/// The process noise the Kalman design assumes (observer.kalman.*); the measurement noise is the
/// scenario's noise.* (observer/kalman.hpp).
struct KalmanConfig {
  KalmanGain gain = KalmanGain::kSteadyState;
  double initial_wind_std = 1.0;  ///< time_varying: prior std of the wind at t = 0 [m/s^2]
  double position_std = 1e-3;  ///< per-period process noise std on x, y, z [m]
  double state_std = 1e-3;     ///< per-period process noise std on the other 7 model states [SI unit of each]
  double wind_rate = 0.05;  ///< random-walk rate of the wind [m/s^2 per sqrt(s)]

  /// The observer.kalman.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& k) {
    a.choice("gain", k.gain,
             {.doc = "`steady_state` (the gain of the filter Riccati equation's solution at every step) or "
                     "`time_varying` (each step's gain from the covariance propagated from the first measurement's: "
                     "the optimal filter from t = 0, which converges to the steady-state one)",
              .note = "`time_varying` needs observer.design: kalman"});
    a.number("initial_wind_std", k.initial_wind_std,
             {.unit = "m/s^2", .check = Check::positive(),
              .doc = "time_varying: std of the wind estimate's error at t = 0 (the estimate starts at 0; the state "
                     "estimate starts at the first measurement with the covariance of noise.*)"});
    a.number("position_std", k.position_std,
             {.unit = "m", .check = Check::positive(),
              .doc = "std of the process noise on x, y, z per control period (W's first 3 diagonal entries are its "
                     "square)"});
    a.number("state_std", k.state_std,
             {.check = Check::positive(),
              .doc = "std of the process noise on the other 7 model states per control period, in the SI unit of "
                     "each (W's next 7 diagonal entries are its square)"});
    a.number("wind_rate", k.wind_rate,
             {.unit = "m/s^2/sqrt(s)", .check = Check::positive(),
              .doc = "random-walk rate of the wind: its std grows by wind_rate sqrt(dt) per period (W's last 3 "
                     "diagonal entries are wind_rate^2 dt)"});
  }
};

struct ObserverConfig {
  EstimatorKind type = EstimatorKind::kLuenberger;
  ObserverDesignMethod design = ObserverDesignMethod::kPlace;
  /// 13 desired eigenvalues of A_aug - L C_aug (paper's values); complex ones in conjugate pairs.
  std::vector<std::complex<double>> eigenvalues{-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3,
                                                0.3,  0.6,  0.6,  -0.05, -0.05, -0.05};
  KalmanConfig kalman;  ///< process noise of observer.design: kalman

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
             {.doc = "how the gain is chosen: SLICOT SB01BD on the dual (`place`, like the paper), the "
                     "per-axis gain whose wind estimate uses velocity innovations only (`decoupled`, see "
                     "docs/model.md), or the steady-state Kalman filter of the augmented model from noise.* and "
                     "observer.kalman.* (`kalman`: the eigenvalues are then not used)",
              .note = "`decoupled`: at most 3 complex pairs"});
    a.group("kalman", o.kalman, "the process noise of the Kalman design");
  }
};

}  // namespace quadmpc
