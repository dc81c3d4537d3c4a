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
  void horizon(const std::string& path, int n, int max) const {
    const std::string range = "1 to " + std::to_string(max) + " steps";
    if (n <= 0) fail(path, "empty horizon (expected " + range + ", got " + std::to_string(n) + ")");
    if (n > max) fail(path, "out of range (expected " + range + ", got " + std::to_string(n) + ")");
  }

  /// The start or goal must lie outside every inflated cylinder (x-y distance from the centre
  /// at least radius + vehicle.radius + controller.obstacle_margin).
  void outside_obstacles(const Scenario& s, const std::string& point_path, const char* point_name,
                         const Vector3& p) const {
    for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
      const Cylinder& c = s.obstacles[i];
      const double inflated = c.radius + obstacles::inflation(s.vehicle.radius, s.controller.obstacle_margin);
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

/// Checks each key's own constraint (FieldMeta::check, list sizes) as the declaration states it,
/// in declaration order; `skip` names a top-level key left out (checked on its own first).
class FieldChecker {
 public:
  FieldChecker(const Checker& check, std::string prefix, std::string_view skip = "")
      : check_(check), prefix_(std::move(prefix)), skip_(skip) {}

  void number(std::string_view name, const double& v, const FieldMeta& m) { value(path(name), v, m); }
  void integer(std::string_view name, const int& v, const FieldMeta& m) { integer_value(path(name), v, m); }
  void integer(std::string_view, const std::uint64_t&, const FieldMeta&) {}  // every value is valid
  void text(std::string_view, const std::string&, const FieldMeta&) {}        // the name: checked below
  template <class Enum>
  void choice(std::string_view, const Enum&, const FieldMeta&) {}             // decoded from its names
  template <class T, std::size_t N>
  void numbers(std::string_view name, const std::array<T*, N>& v, const FieldMeta& m) {
    for (std::size_t i = 0; i < N; ++i) value(path(name) + "." + std::to_string(i), *v[i], m);
  }
  template <class T, std::size_t N>
  void integers(std::string_view name, const std::array<T*, N>& v, const FieldMeta& m) {
    for (std::size_t i = 0; i < N; ++i) integer_value(path(name) + "." + std::to_string(i), *v[i], m);
  }
  void poles(std::string_view name, const std::vector<std::complex<double>>& v, const FieldMeta& m) {
    if (m.items != 0 && v.size() != m.items)
      check_.fail(path(name), "wrong number of " + std::string(name) + " (expected " + std::to_string(m.items) +
                                  ", got " + std::to_string(v.size()) + ")");
    for (std::size_t i = 0; i < v.size(); ++i) {
      check_.finite(path(name) + "." + std::to_string(i), v[i].real());
      check_.finite(path(name) + "." + std::to_string(i), v[i].imag());
    }
  }
  template <class Item>
  void list(std::string_view name, const std::vector<Item>& items, const FieldMeta& m) {
    if (m.max_items != 0 && items.size() > m.max_items)
      check_.fail(path(name), "too many " + std::string(name) + " (expected at most " +
                                  std::to_string(m.max_items) + ", got " + std::to_string(items.size()) + ")");
    for (std::size_t i = 0; i < items.size(); ++i) {
      FieldChecker item(check_, path(name) + "." + std::to_string(i));
      Item::fields(item, items[i]);
    }
  }
  template <class Declare>
  void group(std::string_view name, std::string_view, Declare&& declare) {
    if (prefix_.empty() && name == skip_) return;
    FieldChecker children(check_, path(name));
    declare(children);
  }
  template <class Struct>
  void group(std::string_view name, const Struct& value, std::string_view doc) {
    group(name, doc, [&value](FieldChecker& g) { Struct::fields(g, value); });
  }

 private:
  std::string path(std::string_view name) const {
    return prefix_.empty() ? std::string(name) : prefix_ + "." + std::string(name);
  }
  static std::string unit_text(const FieldMeta& m) { return m.unit == "-" ? "" : " " + std::string(m.unit); }

  void value(const std::string& p, double x, const FieldMeta& m) const {
    switch (m.check.kind) {
      case Check::Kind::kPositive: return check_.positive(p, x, unit_text(m));
      case Check::Kind::kNonNegative: return check_.non_negative(p, x, unit_text(m));
      case Check::Kind::kInterval: return check_.interval(p, x, m.check.lo, m.check.hi, m.check.left_open, unit_text(m));
      default: return check_.finite(p, x);
    }
  }
  void integer_value(const std::string& p, int x, const FieldMeta& m) const {
    const auto lo = static_cast<long long>(m.check.lo), hi = static_cast<long long>(m.check.hi);
    if (m.check.kind == Check::Kind::kRange) check_.integer(p, x, lo, hi);
    if (m.check.kind == Check::Kind::kHorizon) check_.horizon(p, x, static_cast<int>(hi));
  }

  const Checker& check_;
  std::string prefix_;
  std::string_view skip_;
};

/// forest.*: each key's own constraint, then the order of the [min, max] pairs.
void check_forest(const ForestConfig& f, const Checker& check) {
  FieldChecker fields(check, "forest");
  ForestConfig::fields(fields, f);
  check.integer("forest.count.1", f.count_max, f.count_min, static_cast<long long>(obstacles::kMaxObstacles));
  if (!(f.radius_max >= f.radius_min))
    check.fail("forest.radius.1", "out of range (expected >= forest.radius.0 = " + format_double(f.radius_min) +
                                      " m, got " + format_double(f.radius_max) + ")");
  if (!(f.goal_y_max >= f.goal_y_min))
    check.fail("forest.goal_y.1", "out of range (expected >= forest.goal_y.0 = " + format_double(f.goal_y_min) +
                                      " m, got " + format_double(f.goal_y_max) + ")");
  if (!(f.wind_max >= f.wind_min))
    check.fail("forest.wind.1", "out of range (expected >= forest.wind.0 = " + format_double(f.wind_min) +
                                    " m/s^2, got " + format_double(f.wind_max) + ")");
  if (!(f.speed_max >= f.speed_min))
    check.fail("forest.speed.1", "out of range (expected >= forest.speed.0 = " + format_double(f.speed_min) +
                                    " m/s, got " + format_double(f.speed_max) + ")");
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
  FieldChecker fields(check, "", "forest");
  Scenario::fields(fields, s);

  // Only the full model has a yaw state to regulate.
  if (s.goal_yaw != 0.0 && s.controller.model != ControllerModel::kFull)
    check.fail("goal.yaw", "yaw goal without a yaw state (expected 0 unless controller.model is full, got " +
                               format_double(s.goal_yaw) + ")");

  // The nonlinear MPC flies the 12-state rigid body: the full model's observer, target and
  // terminal cost, and thrust that the model itself tilts.
  if (s.controller.type == ControllerKind::kNmpc) {
    if (s.controller.model != ControllerModel::kFull)
      check.fail(check.located("controller.model") ? "controller.model" : "controller.type",
                 "the nmpc controller needs the 12-state model (expected controller.model: full, got " +
                     std::string(enum_name(s.controller.model)) + ")");
    if (s.controller.nmpc.solver == NmpcSolver::kIpopt && s.controller.nmpc.iterations != 1)
      check.fail("controller.nmpc.iterations",
                 "SQP iterations with the Ipopt NLP solver, which iterates to convergence (expected 1 with "
                 "controller.nmpc.solver: ipopt, got " + std::to_string(s.controller.nmpc.iterations) + ")");
    if (s.controller.nmpc.solver == NmpcSolver::kIpopt && s.controller.fault_injection.fraction > 0.0)
      check.fail("controller.fault_injection.fraction",
                 "fault injection with the Ipopt NLP solver, which solves no QP to corrupt (expected 0 with "
                 "controller.nmpc.solver: ipopt, got " + format_double(s.controller.fault_injection.fraction) + ")");
    if (s.controller.tilt_compensation)
      check.fail("controller.tilt_compensation",
                 "tilt compensation with the nmpc controller, whose nonlinear model tilts the thrust itself "
                 "(expected false with controller.type: nmpc, got true)");
    if (s.controller.attitude_compensation)
      check.fail("controller.attitude_compensation",
                 "attitude compensation with the nmpc controller, whose nonlinear model is the rigid body itself "
                 "(expected false with controller.type: nmpc, got true)");
  }
  if (s.controller.attitude_compensation && s.controller.model != ControllerModel::kFull)
    check.fail("controller.attitude_compensation",
               "attitude compensation needs the yaw and its rate in the model (expected controller.model: full, got "
               "paper)");

  // The number of control steps, at the key the user set (duration first).
  if (!(s.control_steps() <= static_cast<double>(kMaxControlSteps))) {
    const std::string key = check.located("duration") || !check.located("controller.dt") ? "duration" : "controller.dt";
    check.fail(key, "too many control steps (expected duration / controller.dt <= " + std::to_string(kMaxControlSteps) +
                        " steps, got " + format_double(s.duration) + " s / " + format_double(s.controller.dt) +
                        " s = " + short_number(s.control_steps()) + " steps)");
  }

  const auto& eigenvalues = s.observer.eigenvalues;
  for (std::size_t i = 0; i < eigenvalues.size(); ++i) {
    const std::string path = "observer.eigenvalues." + std::to_string(i);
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

  if (s.observer.kalman.gain == KalmanGain::kTimeVarying && s.observer.design != ObserverDesignMethod::kKalman)
    check.fail("observer.kalman.gain",
               "time-varying gain without the Kalman design (expected observer.design: kalman, got observer.design: " +
                   std::string(enum_name(s.observer.design)) + ")");

  check.outside_obstacles(s, "start.position", "start position", s.start_position);
  check.outside_obstacles(s, "goal.position", "goal position", s.goal_position);
}

}  // namespace scenario_detail

void validate_scenario(const Scenario& scenario, const std::string& source) {
  scenario_detail::validate_located(scenario, source, {});
}

}  // namespace quadmpc
