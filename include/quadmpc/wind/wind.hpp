#pragma once
// The disturbance the plant flies in (the wind.* keys): a model chosen by name that gives the
// wind, as an acceleration of the vehicle, for each control period. The closed loop holds each
// period's value over the period's RK4 substeps (a zero-order hold, like the rotor forces).
#include <memory>

#include "quadmpc/common/fields.hpp"
#include "quadmpc/common/random.hpp"
#include "quadmpc/common/types.hpp"

namespace quadmpc {

/// Which wind model (wind.model).
enum class WindModelKind {
  kConstant,  ///< wind.acceleration at every instant
  kGusts,     ///< wind.acceleration plus seeded discrete 1 - cos gusts (wind.gusts.*)
};

template <>
struct EnumNames<WindModelKind> {
  static constexpr std::array<std::pair<std::string_view, WindModelKind>, 2> kNames{
      {{"constant", WindModelKind::kConstant}, {"gusts", WindModelKind::kGusts}}};
};

/// Discrete gusts (wind.model: gusts): each gust adds a (1 - cos) pulse
///   a(t) = amplitude (1 - cos(2 pi (t - t0) / duration)) / 2 * n,  t0 <= t <= t0 + duration,
/// in a horizontal direction n uniform in [0, 2 pi); the times between one gust's end and the
/// next one's start are exponential with mean `interval`, the first counted from t = 0.
struct GustConfig {
  double amplitude = 1.0;  ///< peak of a gust [m/s^2]
  double duration = 2.0;   ///< length of a gust [s]
  double interval = 5.0;   ///< mean time between gusts [s]

  /// The wind.gusts.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& g) {
    a.number("amplitude", g.amplitude,
             {.unit = "m/s^2", .check = Check::non_negative(), .doc = "peak acceleration of a 1 - cos gust"});
    a.number("duration", g.duration, {.unit = "s", .check = Check::positive(), .doc = "length of a gust"});
    a.number("interval", g.interval,
             {.unit = "s", .check = Check::positive(),
              .doc = "mean time from one gust's end to the next one's start (exponential; the first from t = 0)"});
  }
};

struct WindConfig {
  WindModelKind model = WindModelKind::kConstant;
  Vector3 acceleration = Vector3::Zero();  ///< constant wind, or the mean of a varying one [m/s^2]
  GustConfig gusts;                        ///< wind.model: gusts

  /// The wind.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& w) {
    a.choice("model", w.model,
             {.doc = "wind model: `constant` (the acceleration below at every instant) or `gusts` (that mean plus "
                     "seeded 1 - cos gusts, wind.gusts.*)"});
    a.numbers("acceleration", std::array{&w.acceleration[0], &w.acceleration[1], &w.acceleration[2]},
              {.unit = "m/s^2", .doc = "constant wind (or the mean of a varying one), as an acceleration of the vehicle"});
    a.group("gusts", w.gusts, "discrete gusts (wind.model: gusts)");
  }
};

namespace wind {

/// A wind model: the disturbance acceleration [m/s^2] of each control period, in order.
class WindModel {
 public:
  virtual ~WindModel() = default;
  /// The wind over the period starting at t [s] (called once per period, t increasing).
  virtual Vector3 acceleration(double t) = 0;
};

/// The same acceleration at every instant.
class ConstantWind final : public WindModel {
 public:
  explicit ConstantWind(const Vector3& a_W) : a_W_(a_W) {}
  Vector3 acceleration(double) override { return a_W_; }

 private:
  Vector3 a_W_;
};

/// The mean wind plus seeded discrete gusts (GustConfig). The gusts are drawn as time goes on,
/// so acceleration() must be called with t increasing.
class GustWind final : public WindModel {
 public:
  GustWind(const Vector3& mean_W, const GustConfig& gusts, std::uint64_t seed);
  Vector3 acceleration(double t) override;
  /// The current (or next) gust: its start [s] and horizontal direction.
  double gust_start() const { return start_; }
  const Vector3& gust_direction() const { return direction_; }

 private:
  void draw_next(double after);
  Vector3 mean_W_;
  GustConfig gusts_;
  Random rng_;
  double start_ = 0.0;
  Vector3 direction_ = Vector3::UnitX();
};

/// The model a scenario names. `seed` drives the draws of the models that make any.
std::unique_ptr<WindModel> make_wind(const WindConfig& config, std::uint64_t seed);

}  // namespace wind
}  // namespace quadmpc
