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
  kDryden,    ///< wind.acceleration plus seeded Dryden turbulence (wind.dryden.*)
};

template <>
struct EnumNames<WindModelKind> {
  static constexpr std::array<std::pair<std::string_view, WindModelKind>, 3> kNames{
      {{"constant", WindModelKind::kConstant},
       {"gusts", WindModelKind::kGusts},
       {"dryden", WindModelKind::kDryden}}};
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

/// Dryden turbulence (wind.model: dryden), with the spectra of MIL-F-8785C. The turbulent air
/// velocity [m/s] has components u along the horizontal direction of the mean wind (world x when
/// the mean has no horizontal part), v horizontal across it (z cross u) and w along world z. Seen
/// from a vehicle that the frozen turbulence passes at `airspeed` V, their one-sided spectra in
/// temporal frequency omega [rad/s] (each integrating to sigma^2 over [0, inf)) are
///   Phi_u(omega) = sigma_u^2 2 L_u / (pi V) / (1 + (L_u omega / V)^2),
///   Phi_v(omega) = sigma_v^2 L_v / (pi V) (1 + 3 (L_v omega / V)^2) / (1 + (L_v omega / V)^2)^2,
/// and Phi_w as Phi_v with sigma_w, L_w. The vehicle feels drag_coefficient times that velocity
/// as an acceleration, added to wind.acceleration.
struct DrydenConfig {
  Vector3 intensity{0.5, 0.5, 0.25};      ///< sigma_u, sigma_v, sigma_w [m/s]
  Vector3 length_scale{23.0, 23.0, 3.0};  ///< L_u, L_v, L_w [m]
  double airspeed = 2.0;                  ///< V, the speed of the frozen turbulence past the vehicle [m/s]
  double drag_coefficient = 0.53;         ///< k [1/s]: the acceleration felt is k times the air velocity

  /// The wind.dryden.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& d) {
    a.numbers("intensity", std::array{&d.intensity[0], &d.intensity[1], &d.intensity[2]},
              {.unit = "m/s", .check = Check::non_negative(),
               .doc = "turbulence std `[sigma_u, sigma_v, sigma_w]`: along the mean wind, across it "
                      "(horizontal), vertical"});
    a.numbers("length_scale", std::array{&d.length_scale[0], &d.length_scale[1], &d.length_scale[2]},
              {.unit = "m", .check = Check::positive(),
               .doc = "Dryden length scales `[L_u, L_v, L_w]` (MIL-F-8785C low altitude at 10 ft: 23, 23, "
                      "3 m)"});
    a.number("airspeed", d.airspeed,
             {.unit = "m/s", .check = Check::positive(),
              .doc = "speed V at which the frozen turbulence passes the vehicle (the mean wind speed); sets "
                     "the time scales L / V"});
    a.number("drag_coefficient", d.drag_coefficient,
             {.unit = "1/s", .check = Check::non_negative(),
              .doc = "linear drag per unit mass k: the vehicle feels k times the turbulent air velocity "
                     "(default 0.25 kg/s / 0.468 kg, Luukkonen 2011)"});
  }
};

struct WindConfig {
  WindModelKind model = WindModelKind::kConstant;
  Vector3 acceleration = Vector3::Zero();  ///< constant wind, or the mean of a varying one [m/s^2]
  GustConfig gusts;                        ///< wind.model: gusts
  DrydenConfig dryden;                     ///< wind.model: dryden

  /// The wind.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& w) {
    a.choice("model", w.model,
             {.doc = "wind model: `constant` (the acceleration below at every instant), `gusts` (that mean "
                     "plus seeded 1 - cos gusts, wind.gusts.*) or `dryden` (that mean plus seeded Dryden "
                     "turbulence, wind.dryden.*)"});
    a.numbers("acceleration", std::array{&w.acceleration[0], &w.acceleration[1], &w.acceleration[2]},
              {.unit = "m/s^2", .doc = "constant wind (or the mean of a varying one), as an acceleration of the vehicle"});
    a.group("gusts", w.gusts, "discrete gusts (wind.model: gusts)");
    a.group("dryden", w.dryden, "Dryden turbulence (wind.model: dryden)");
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

/// The mean wind plus seeded Dryden turbulence (DrydenConfig), sampled every `dt` [s]: each call
/// of acceleration() is the next period (the first is t = 0). The samples are those of the
/// continuous shaping filters driven by white noise, exactly: the first-order u filter as its
/// AR(1), the second-order v and w filters by the exact transition and noise covariance of
/// their state over dt, the initial state drawn from the stationary distribution. So the series
/// has the continuous process's autocovariance at every lag k dt, whatever dt.
class DrydenWind final : public WindModel {
 public:
  DrydenWind(const Vector3& mean_W, const DrydenConfig& dryden, double dt, std::uint64_t seed);
  Vector3 acceleration(double t) override;
  /// The turbulent air velocity (u, v, w) [m/s] of the current period (after a call).
  const Vector3& air_velocity() const { return velocity_; }
  /// World frame directions of u, v, w (the columns).
  const Matrix3& axes() const { return axes_; }

 private:
  Vector3 mean_W_;
  double drag_ = 0.0;
  Matrix3 axes_;
  Vector3 sigma_;
  Random rng_;
  // u: x_{k+1} = a x_k + b n_k, unit stationary variance.
  double a_u_ = 0.0, b_u_ = 0.0, x_u_ = 0.0;
  // v, w: the state of (1 + sqrt(3) s) / (1 + s)^2 in time units of L / V, scaled to identity
  // stationary covariance, its transition over dt and the Cholesky factor of its per-period noise
  // covariance; the output (x1 + sqrt(3) x2) / 2 has unit variance.
  std::array<Eigen::Matrix2d, 2> phi_, chol_;
  std::array<Eigen::Vector2d, 2> x_;
  Vector3 velocity_ = Vector3::Zero();
  bool started_ = false;
};

/// The model a scenario names, sampled every `dt` [s] (controller.dt). `seed` drives the draws of
/// the models that make any.
std::unique_ptr<WindModel> make_wind(const WindConfig& config, double dt, std::uint64_t seed);

}  // namespace wind
}  // namespace quadmpc
