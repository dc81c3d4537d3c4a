#include "quadmpc/wind/wind.hpp"

#include <algorithm>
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

namespace {

/// 1 - e^-x (1 + x + x^2 / 2) for x >= 0 (the regularised incomplete gamma P(3, x)), without the
/// cancellation of that form for small x, where it is x^3 / 6 + O(x^4).
double gamma_p3(double x) {
  if (x >= 1.0) return 1.0 - std::exp(-x) * (1.0 + x + 0.5 * x * x);
  double term = x * x * x / 6.0, sum = 0.0;
  for (int k = 4; term > 1e-17 * sum; ++k) {
    sum += term;
    term *= x / k;
  }
  return std::exp(-x) * sum;
}

}  // namespace

DrydenWind::DrydenWind(const Vector3& mean_W, const DrydenConfig& dryden, double dt, std::uint64_t seed)
    : mean_W_(mean_W), drag_(dryden.drag_coefficient), sigma_(dryden.intensity), rng_(seed) {
  // u along the mean wind's horizontal direction, v horizontal across it, w up.
  const Vector3 horizontal(mean_W.x(), mean_W.y(), 0.0);
  const Vector3 e_u = horizontal.norm() > 0.0 ? Vector3(horizontal.normalized()) : Vector3::UnitX();
  axes_.col(0) = e_u;
  axes_.col(1) = Vector3(-e_u.y(), e_u.x(), 0.0);  // z cross u
  axes_.col(2) = Vector3::UnitZ();

  // Each filter in time units of L / V: h = dt V / L periods of its own time constant.
  const double h_u = dt * dryden.airspeed / dryden.length_scale[0];
  a_u_ = std::exp(-h_u);
  b_u_ = std::sqrt(-std::expm1(-2.0 * h_u));  // sqrt(1 - a^2)
  for (int i = 0; i < 2; ++i) {
    // x1' = x2, x2' = -x1 - 2 x2 + 2 n (n unit white noise): the double pole at -1, stationary
    // covariance I. Transition e^{A h} = e^-h [[1 + h, h], [-h, 1 - h]]; noise covariance over
    // the period I - e^{A h} e^{A' h}, whose entries are below.
    const double h = dt * dryden.airspeed / dryden.length_scale[1 + i];
    const double e = std::exp(-h), e2 = std::exp(-2.0 * h), x = 2.0 * h;
    phi_[i] << e * (1.0 + h), e * h, -e * h, e * (1.0 - h);
    const double q11 = gamma_p3(x);                               // 1 - e^-2h (1 + 2h + 2h^2)
    const double q12 = 2.0 * h * h * e2;                          // e^-2h 2h^2
    const double q22 = -std::expm1(-x) + e2 * (x - 0.5 * x * x);  // 1 - e^-2h (1 - 2h + 2h^2)
    const double l11 = std::sqrt(q11);
    const double l21 = l11 > 0.0 ? q12 / l11 : 0.0;
    chol_[i] << l11, 0.0, l21, std::sqrt(std::max(q22 - l21 * l21, 0.0));
  }
}

Vector3 DrydenWind::acceleration(double) {
  // Five standard normals per period, drawn in this order: u, then v's two, then w's two (one
  // statement each: the order of a constructor's arguments is unspecified).
  const auto normal2 = [this] {
    Eigen::Vector2d n;
    n[0] = rng_.normal();
    n[1] = rng_.normal();
    return n;
  };
  if (!started_) {  // the stationary distribution: unit variance, identity covariance
    x_u_ = rng_.normal();
    for (auto& x : x_) x = normal2();
    started_ = true;
  } else {
    x_u_ = a_u_ * x_u_ + b_u_ * rng_.normal();
    for (int i = 0; i < 2; ++i) x_[i] = phi_[i] * x_[i] + chol_[i] * normal2();
  }
  const auto output = [](const Eigen::Vector2d& x) { return 0.5 * (x[0] + std::numbers::sqrt3 * x[1]); };
  velocity_ = sigma_.cwiseProduct(Vector3(x_u_, output(x_[0]), output(x_[1])));
  return mean_W_ + drag_ * (axes_ * velocity_);
}

std::unique_ptr<WindModel> make_wind(const WindConfig& config, double dt, std::uint64_t seed) {
  switch (config.model) {
    case WindModelKind::kDryden:
      return std::make_unique<DrydenWind>(config.acceleration, config.dryden, dt, seed);
    case WindModelKind::kGusts: return std::make_unique<GustWind>(config.acceleration, config.gusts, seed);
    case WindModelKind::kConstant: break;
  }
  return std::make_unique<ConstantWind>(config.acceleration);
}

}  // namespace quadmpc::wind
