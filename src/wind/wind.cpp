#include "quadmpc/wind/wind.hpp"

#include <cmath>
#include <numbers>

namespace quadmpc::wind {

GustWind::GustWind(const Vector3& mean_W, const GustConfig& gusts, std::uint64_t seed)
    : mean_W_(mean_W), gusts_(gusts), rng_(seed) {
  draw_next(0.0);
}

void GustWind::draw_next(double after) {
  // Exponential gap by inversion (1 - u is in (0, 1]), then a direction uniform in [0, 2 pi).
  start_ = after - gusts_.interval * std::log(1.0 - rng_.uniform());
  const double angle = 2.0 * std::numbers::pi * rng_.uniform();
  direction_ = Vector3(std::cos(angle), std::sin(angle), 0.0);
}

Vector3 GustWind::acceleration(double t) {
  while (t > start_ + gusts_.duration) draw_next(start_ + gusts_.duration);
  if (t < start_) return mean_W_;
  const double phase = 2.0 * std::numbers::pi * (t - start_) / gusts_.duration;
  return mean_W_ + gusts_.amplitude * 0.5 * (1.0 - std::cos(phase)) * direction_;
}

std::unique_ptr<WindModel> make_wind(const WindConfig& config, std::uint64_t seed) {
  switch (config.model) {
    case WindModelKind::kGusts: return std::make_unique<GustWind>(config.acceleration, config.gusts, seed);
    case WindModelKind::kConstant: break;
  }
  return std::make_unique<ConstantWind>(config.acceleration);
}

}  // namespace quadmpc::wind
