#pragma once
// The disturbance the plant flies in (the wind.* keys): a model chosen by name that gives the
// wind, as an acceleration of the vehicle, for each control period. The closed loop holds each
// period's value over the period's RK4 substeps (a zero-order hold, like the rotor forces).
#include <memory>

#include "quadmpc/common/fields.hpp"
#include "quadmpc/common/types.hpp"

namespace quadmpc {

/// Which wind model (wind.model).
enum class WindModelKind {
  kConstant,  ///< wind.acceleration at every instant
};

template <>
struct EnumNames<WindModelKind> {
  static constexpr std::array<std::pair<std::string_view, WindModelKind>, 1> kNames{
      {{"constant", WindModelKind::kConstant}}};
};

struct WindConfig {
  WindModelKind model = WindModelKind::kConstant;
  Vector3 acceleration = Vector3::Zero();  ///< constant wind, or the mean of a varying one [m/s^2]

  /// The wind.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& w) {
    a.choice("model", w.model, {.doc = "wind model: `constant` (the acceleration below at every instant)"});
    a.numbers("acceleration", std::array{&w.acceleration[0], &w.acceleration[1], &w.acceleration[2]},
              {.unit = "m/s^2", .doc = "constant wind, as an acceleration of the vehicle"});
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

/// The model a scenario names. `seed` drives the draws of the models that make any.
std::unique_ptr<WindModel> make_wind(const WindConfig& config, std::uint64_t seed);

}  // namespace wind
}  // namespace quadmpc
