// Semantic validation of a Scenario: ranges, counts, geometry, observer poles. Run by the
// loaders after the file and the overrides (so an override can repair a file value), and
// available on its own for scenarios built in code.
#include <cmath>
#include <cstdio>

#include "quadmpc/scenario/loader.hpp"
#include "scenario/detail.hpp"

namespace quadmpc {
namespace scenario_detail {
namespace {

/// Computed quantities (distances, moduli) in messages: 4 significant digits.
std::string short_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}

std::string eigenvalue_text(std::complex<double> z) {
  if (z.imag() == 0.0) return format_double(z.real());
  return std::string("[") + format_double(z.real()) + ", " + format_double(z.imag()) + "]";
}

class Checker {
 public:
  Checker(const std::string& source, const Locations& locations)
      : source_(source), locations_(locations) {}

  /// Where `path` was set: the path itself, else its nearest recorded ancestor, else unknown.
  Location where(std::string path) const {
    for (;;) {
      if (auto it = locations_.find(path); it != locations_.end()) return it->second;
      if (path.empty()) return {source_, 0, 0};
      const std::size_t dot = path.rfind('.');
      path = dot == std::string::npos ? "" : path.substr(0, dot);
    }
  }

  /// True if `path` or something below it was set in the input.
  bool located(const std::string& path) const {
    auto it = locations_.lower_bound(path);
    return it != locations_.end() &&
           (it->first == path || it->first.compare(0, path.size() + 1, path + ".") == 0);
  }

  /// Location of `path` or, if only parts of it were set (--set start.position.0=...), the first.
  Location where_located(const std::string& path) const {
    auto it = locations_.lower_bound(path);
    if (it != locations_.end() && it->first == path) return it->second;
    if (located(path)) return it->second;
    return where(path);
  }

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    scenario_detail::fail(where(path), path, message);
  }

  void finite(const std::string& path, double x) const {
    if (!std::isfinite(x))
      fail(path, "non-finite number (expected a finite number, got " + format_double(x) + ")");
  }
  void finite(const std::string& path, const Vector3& v) const {
    for (int i = 0; i < 3; ++i) finite(path + "." + std::to_string(i), v[i]);
  }
  void positive(const std::string& path, double x, const std::string& unit = "") const {
    finite(path, x);
    if (!(x > 0.0)) fail(path, "out of range (expected > 0" + unit + ", got " + format_double(x) + ")");
  }
  void non_negative(const std::string& path, double x, const std::string& unit = "") const {
    finite(path, x);
    if (!(x >= 0.0)) fail(path, "out of range (expected >= 0" + unit + ", got " + format_double(x) + ")");
  }
  /// lo < x <= hi (left_open) or lo <= x <= hi.
  void interval(const std::string& path, double x, double lo, double hi, bool left_open,
                const std::string& unit = "") const {
    finite(path, x);
    const bool ok = (left_open ? x > lo : x >= lo) && x <= hi;
    if (!ok)
      fail(path, "out of range (expected a value in " + std::string(left_open ? "(" : "[") +
                     format_double(lo) + ", " + format_double(hi) + "]" + unit + ", got " +
                     format_double(x) + ")");
  }
  void integer(const std::string& path, long long x, long long lo, long long hi) const {
    if (x < lo || x > hi)
      fail(path, "out of range (expected " + std::to_string(lo) + " to " + std::to_string(hi) +
                     ", got " + std::to_string(x) + ")");
  }
  void horizon(const std::string& path, int n) const {
    if (n <= 0) fail(path, "empty horizon (expected 1 to 200 steps, got " + std::to_string(n) + ")");
    if (n > 200) fail(path, "out of range (expected 1 to 200 steps, got " + std::to_string(n) + ")");
  }

  /// The start or goal must lie outside every inflated cylinder (x-y distance from the centre
  /// at least radius + vehicle.radius + controller.obstacle_margin).
  void outside_obstacles(const Scenario& s, const std::string& point_path, const char* point_name,
                         const Vector3& p) const {
    for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
      const Cylinder& c = s.obstacles[i];
      const double inflated = c.radius + s.vehicle.radius + s.controller.obstacle_margin;
      const double distance = std::hypot(p.x() - c.cx, p.y() - c.cy);
      if (!(distance < inflated)) continue;
      const std::string obstacle_path = "obstacles." + std::to_string(i);
      // Point at what the user wrote: the start/goal if given, else the obstacle.
      if (located(point_path) || !located(obstacle_path)) {
        scenario_detail::fail(
            where_located(point_path), point_path,
            "inside inflated obstacle " + std::to_string(i) + " (expected an x-y distance from (" +
                format_double(c.cx) + ", " + format_double(c.cy) + ") of at least " +
                short_number(inflated) + " m = radius + vehicle.radius + controller.obstacle_margin, got " +
                short_number(distance) + " m)");
      }
      scenario_detail::fail(
          where(obstacle_path), obstacle_path,
          std::string("inflated obstacle contains the ") + point_name + " (expected an x-y distance from " +
              point_path + " (" + format_double(p.x()) + ", " + format_double(p.y()) + ") of at least " +
              short_number(inflated) + " m = radius + vehicle.radius + controller.obstacle_margin, got " +
              short_number(distance) + " m)");
    }
  }

 private:
  const std::string& source_;
  const Locations& locations_;
};

/// forest.*: finite values, ordered ranges, at most kMaxObstacles cylinders.
void check_forest(const ForestConfig& f, const Checker& check) {
  const int max_count = static_cast<int>(kMaxObstacles);
  check.integer("forest.count.0", f.count_min, 0, max_count);
  check.integer("forest.count.1", f.count_max, f.count_min, max_count);
  check.positive("forest.radius.0", f.radius_min, " m");
  check.finite("forest.radius.1", f.radius_max);
  if (!(f.radius_max >= f.radius_min))
    check.fail("forest.radius.1", "out of range (expected >= forest.radius.0 = " + format_double(f.radius_min) +
                                      " m, got " + format_double(f.radius_max) + ")");
  check.non_negative("forest.spacing", f.spacing, " m");
  check.non_negative("forest.corridor_width", f.corridor_width, " m");
  check.integer("forest.corridor_segments", f.corridor_segments, 1, 100);
  check.non_negative("forest.corridor_lateral", f.corridor_lateral, " m");
  check.positive("forest.length", f.length, " m");
  check.positive("forest.width", f.width, " m");
  check.finite("forest.goal_y.0", f.goal_y_min);
  check.finite("forest.goal_y.1", f.goal_y_max);
  if (!(f.goal_y_max >= f.goal_y_min))
    check.fail("forest.goal_y.1", "out of range (expected >= forest.goal_y.0 = " + format_double(f.goal_y_min) +
                                      " m, got " + format_double(f.goal_y_max) + ")");
  check.finite("forest.altitude", f.altitude);
  check.non_negative("forest.endpoint_clearance", f.endpoint_clearance, " m");
  check.non_negative("forest.wind.0", f.wind_min, " m/s^2");
  check.finite("forest.wind.1", f.wind_max);
  if (!(f.wind_max >= f.wind_min))
    check.fail("forest.wind.1", "out of range (expected >= forest.wind.0 = " + format_double(f.wind_min) +
                                    " m/s^2, got " + format_double(f.wind_max) + ")");
}

}  // namespace

void validate_forest_located(const Scenario& s, const std::string& source, const Locations& locations) {
  check_forest(s.forest, Checker(source, locations));
}

void validate_located(const Scenario& s, const std::string& source, const Locations& locations) {
  const Checker check(source, locations);
  check_forest(s.forest, check);

  if (s.name.empty()) check.fail("name", "empty name (expected a non-empty string, got \"\")");
  for (char ch : s.name)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
      check.fail("name", "control character in name (expected a one-line printable name, got \"" +
                             sanitize(s.name) + "\")");
  check.positive("duration", s.duration, " s");
  check.positive("gravity", s.gravity, " m/s^2");

  check.positive("vehicle.mass", s.vehicle.mass, " kg");
  check.positive("vehicle.arm_length", s.vehicle.arm_length, " m");
  for (int i = 0; i < 3; ++i)
    check.positive("vehicle.inertia." + std::to_string(i), s.vehicle.inertia[i], " kg m^2");
  check.non_negative("vehicle.yaw_moment_coefficient", s.vehicle.yaw_moment_coefficient, " m");
  check.non_negative("vehicle.radius", s.vehicle.radius, " m");

  check.finite("start.position", s.start_position);
  check.finite("goal.position", s.goal_position);
  check.positive("goal.tolerance", s.goal_tolerance, " m");

  if (s.obstacles.size() > kMaxObstacles)
    check.fail("obstacles", "too many obstacles (expected at most " + std::to_string(kMaxObstacles) +
                                ", got " + std::to_string(s.obstacles.size()) + ")");
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const std::string path = "obstacles." + std::to_string(i);
    check.finite(path + ".center.0", s.obstacles[i].cx);
    check.finite(path + ".center.1", s.obstacles[i].cy);
    check.positive(path + ".radius", s.obstacles[i].radius, " m");
  }

  check.finite("wind.acceleration", s.wind_acceleration);
  check.non_negative("noise.position_std", s.noise_position_std, " m");
  check.non_negative("noise.other_std", s.noise_other_std);
  check.integer("plant.substeps", s.plant_substeps, 1, 1000);

  const ControllerConfig& c = s.controller;
  check.interval("controller.dt", c.dt, 0.0, 1.0, true, " s");
  check.horizon("controller.stage1.horizon", c.stage1_horizon);
  check.horizon("controller.stage2.horizon", c.stage2_horizon);
  check.positive("controller.stage2.terminal_level", c.stage2_terminal_level);
  check.non_negative("controller.weights.position_xy", c.weights.position_xy);
  check.non_negative("controller.weights.position_z", c.weights.position_z);
  check.non_negative("controller.weights.velocity", c.weights.velocity);
  check.non_negative("controller.weights.angle", c.weights.angle);
  check.non_negative("controller.weights.angular_rate", c.weights.angular_rate);
  check.positive("controller.weights.input", c.weights.input);
  check.interval("controller.max_tilt", c.max_tilt, 0.0, 1.2, true, " rad");
  check.non_negative("controller.obstacle_margin", c.obstacle_margin, " m");
  check.interval("controller.random_tilt", c.random_tilt, 0.0, 0.5, false, " rad");
  check.positive("controller.soft_penalty", c.soft_penalty);
  check.non_negative("controller.stage2_switch_margin", c.stage2_switch_margin, " m");
  check.integer("controller.max_iterations", c.max_iterations, 1, 10000);
  check.interval("controller.fault_injection.fraction", c.fault_injection.fraction, 0.0, 1.0, false, "");

  const auto& eigenvalues = s.observer.eigenvalues;
  if (eigenvalues.size() != kEigenvalueCount)
    check.fail("observer.eigenvalues", "wrong number of eigenvalues (expected " +
                                           std::to_string(kEigenvalueCount) + ", got " +
                                           std::to_string(eigenvalues.size()) + ")");
  for (std::size_t i = 0; i < eigenvalues.size(); ++i) {
    const std::string path = "observer.eigenvalues." + std::to_string(i);
    check.finite(path, eigenvalues[i].real());
    check.finite(path, eigenvalues[i].imag());
    if (!(std::abs(eigenvalues[i]) < 1.0))
      check.fail(path, "eigenvalue outside the unit circle (expected |lambda| < 1, got |" +
                           eigenvalue_text(eigenvalues[i]) + "| = " +
                           short_number(std::abs(eigenvalues[i])) + ")");
  }
  // Complex poles come in conjugate pairs, each followed immediately by its conjugate, so the
  // observer gain is real.
  for (std::size_t i = 0; i < eigenvalues.size(); ++i) {
    if (eigenvalues[i].imag() == 0.0) continue;
    const std::complex<double> conjugate = std::conj(eigenvalues[i]);
    if (i + 1 == eigenvalues.size() || eigenvalues[i + 1] != conjugate)
      check.fail("observer.eigenvalues." + std::to_string(i),
                 "complex eigenvalue without its conjugate (expected " + eigenvalue_text(conjugate) +
                     " as the next entry, got " +
                     (i + 1 == eigenvalues.size() ? std::string("the end of the list")
                                                  : eigenvalue_text(eigenvalues[i + 1])) +
                     ")");
    ++i;  // skip the conjugate
  }

  check.outside_obstacles(s, "start.position", "start position", s.start_position);
  check.outside_obstacles(s, "goal.position", "goal position", s.goal_position);
}

}  // namespace scenario_detail

void validate_scenario(const Scenario& scenario, const std::string& source) {
  scenario_detail::validate_located(scenario, source, {});
}

}  // namespace quadmpc
