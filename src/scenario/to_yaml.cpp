// Scenario -> YAML (every key, in the loader's format) and exact equality.
#include "quadmpc/scenario/loader.hpp"
#include "scenario/detail.hpp"

namespace quadmpc {
namespace {

using scenario_detail::format_double;

/// A double-quoted YAML string. Bytes >= 0x80 pass through (the name is UTF-8).
std::string quoted(const std::string& text) {
  static const char* kHex = "0123456789abcdef";
  std::string out = "\"";
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') out += {'\\', ch};
    else if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) out += {'\\', 'x', kHex[c >> 4], kHex[c & 15]};
    else out += ch;
  }
  return out + "\"";
}

std::string list(const Vector3& v) {
  return std::string("[") + format_double(v[0]) + ", " + format_double(v[1]) + ", " + format_double(v[2]) + "]";
}

const char* name_of(Discretization d) { return d == Discretization::kEuler ? "euler" : "zoh"; }
const char* name_of(SolverKind k) { return k == SolverKind::kIpopt ? "ipopt" : "riccati"; }

}  // namespace

std::string to_yaml(const Scenario& s) {
  const VehicleParams& v = s.vehicle;
  const ControllerConfig& c = s.controller;
  const Weights& w = c.weights;
  auto num = [](double x) { return format_double(x); };
  std::string y;
  y += "# quadmpc scenario, fully resolved (every key; units and meaning in scenarios/README.md).\n";
  y += "name: " + quoted(s.name) + "\n";
  y += "seed: " + std::to_string(s.seed) + "\n";
  y += "duration: " + num(s.duration) + "\n";
  y += "gravity: " + num(s.gravity) + "\n";
  y += "vehicle:\n";
  y += "  mass: " + num(v.mass) + "\n";
  y += "  arm_length: " + num(v.arm_length) + "\n";
  y += "  inertia: " + list(v.inertia) + "\n";
  y += "  yaw_moment_coefficient: " + num(v.yaw_moment_coefficient) + "\n";
  y += "  radius: " + num(v.radius) + "\n";
  y += "start:\n  position: " + list(s.start_position) + "\n";
  y += "goal:\n  position: " + list(s.goal_position) + "\n";
  y += "  tolerance: " + num(s.goal_tolerance) + "\n";
  if (s.obstacles.empty()) {
    y += "obstacles: []\n";
  } else {
    y += "obstacles:\n";
    for (const Cylinder& o : s.obstacles)
      y += "  - {center: [" + num(o.cx) + ", " + num(o.cy) + "], radius: " + num(o.radius) + "}\n";
  }
  y += "wind:\n  acceleration: " + list(s.wind_acceleration) + "\n";
  y += "noise:\n";
  y += "  position_std: " + num(s.noise_position_std) + "\n";
  y += "  other_std: " + num(s.noise_other_std) + "\n";
  y += "plant:\n  substeps: " + std::to_string(s.plant_substeps) + "\n";
  y += "controller:\n";
  y += "  dt: " + num(c.dt) + "\n";
  y += std::string("  discretization: ") + name_of(c.discretization) + "\n";
  y += std::string("  solver: ") + name_of(c.solver) + "\n";
  y += "  stage1:\n    horizon: " + std::to_string(c.stage1_horizon) + "\n";
  y += "  stage2:\n    horizon: " + std::to_string(c.stage2_horizon) + "\n";
  y += "    terminal_level: " + num(c.stage2_terminal_level) + "\n";
  y += "  weights:\n";
  y += "    position_xy: " + num(w.position_xy) + "\n";
  y += "    position_z: " + num(w.position_z) + "\n";
  y += "    velocity: " + num(w.velocity) + "\n";
  y += "    angle: " + num(w.angle) + "\n";
  y += "    angular_rate: " + num(w.angular_rate) + "\n";
  y += "    input: " + num(w.input) + "\n";
  y += "  max_tilt: " + num(c.max_tilt) + "\n";
  y += "  obstacle_margin: " + num(c.obstacle_margin) + "\n";
  y += "  random_tilt: " + num(c.random_tilt) + "\n";
  y += "  soft_penalty: " + num(c.soft_penalty) + "\n";
  y += "  stage2_switch_margin: " + num(c.stage2_switch_margin) + "\n";
  y += "  max_iterations: " + std::to_string(c.max_iterations) + "\n";
  y += std::string("  tilt_compensation: ") + (c.tilt_compensation ? "true" : "false") + "\n";
  y += "  fault_injection:\n    fraction: " + num(c.fault_injection.fraction) + "\n";
  {
    const char* modes[] = {"fail", "nan", "wrong_size", "mixed"};
    y += std::string("    mode: ") + modes[static_cast<int>(c.fault_injection.mode)] + "\n";
  }
  y += "observer:\n  eigenvalues: [";
  for (std::size_t i = 0; i < s.observer.eigenvalues.size(); ++i) {
    const std::complex<double> z = s.observer.eigenvalues[i];
    y += i == 0 ? "" : ", ";
    y += z.imag() == 0.0 ? num(z.real()) : std::string("[") + num(z.real()) + ", " + num(z.imag()) + "]";
  }
  y += "]\n";
  y += std::string("  design: ") + (s.observer.design == ObserverDesignMethod::kPlace ? "place" : "decoupled") + "\n";
  const ForestConfig& f = s.forest;
  auto range = [&](double lo, double hi) { return "[" + num(lo) + ", " + num(hi) + "]"; };
  y += "forest:\n";
  y += std::string("  enabled: ") + (f.enabled ? "true" : "false") + "\n";
  y += "  count: [" + std::to_string(f.count_min) + ", " + std::to_string(f.count_max) + "]\n";
  y += "  radius: " + range(f.radius_min, f.radius_max) + "\n";
  y += "  spacing: " + num(f.spacing) + "\n";
  y += "  corridor_width: " + num(f.corridor_width) + "\n";
  y += "  corridor_segments: " + std::to_string(f.corridor_segments) + "\n";
  y += "  corridor_lateral: " + num(f.corridor_lateral) + "\n";
  y += "  length: " + num(f.length) + "\n";
  y += "  width: " + num(f.width) + "\n";
  y += "  goal_y: " + range(f.goal_y_min, f.goal_y_max) + "\n";
  y += "  altitude: " + num(f.altitude) + "\n";
  y += "  endpoint_clearance: " + num(f.endpoint_clearance) + "\n";
  y += "  wind: " + range(f.wind_min, f.wind_max) + "\n";
  return y;
}

bool operator==(const Scenario& a, const Scenario& b) {
  const auto same_vehicle = [](const VehicleParams& x, const VehicleParams& y) {
    return x.mass == y.mass && x.arm_length == y.arm_length && x.inertia == y.inertia &&
           x.yaw_moment_coefficient == y.yaw_moment_coefficient && x.radius == y.radius;
  };
  const auto same_obstacles = [](const std::vector<Cylinder>& x, const std::vector<Cylinder>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i].cx != y[i].cx || x[i].cy != y[i].cy || x[i].radius != y[i].radius) return false;
    return true;
  };
  const auto same_weights = [](const Weights& x, const Weights& y) {
    return x.position_xy == y.position_xy && x.position_z == y.position_z && x.velocity == y.velocity &&
           x.angle == y.angle && x.angular_rate == y.angular_rate && x.input == y.input;
  };
  const auto same_controller = [&](const ControllerConfig& x, const ControllerConfig& y) {
    return x.dt == y.dt && x.discretization == y.discretization && x.solver == y.solver &&
           x.stage1_horizon == y.stage1_horizon && x.stage2_horizon == y.stage2_horizon &&
           x.stage2_terminal_level == y.stage2_terminal_level && same_weights(x.weights, y.weights) &&
           x.max_tilt == y.max_tilt && x.obstacle_margin == y.obstacle_margin &&
           x.random_tilt == y.random_tilt && x.soft_penalty == y.soft_penalty &&
           x.stage2_switch_margin == y.stage2_switch_margin && x.max_iterations == y.max_iterations &&
           x.tilt_compensation == y.tilt_compensation &&
           x.fault_injection.fraction == y.fault_injection.fraction && x.fault_injection.mode == y.fault_injection.mode;
  };
  const auto same_forest = [](const ForestConfig& x, const ForestConfig& y) {
    return x.enabled == y.enabled && x.count_min == y.count_min && x.count_max == y.count_max &&
           x.radius_min == y.radius_min && x.radius_max == y.radius_max && x.spacing == y.spacing &&
           x.corridor_width == y.corridor_width && x.corridor_segments == y.corridor_segments &&
           x.corridor_lateral == y.corridor_lateral && x.length == y.length && x.width == y.width &&
           x.goal_y_min == y.goal_y_min && x.goal_y_max == y.goal_y_max && x.altitude == y.altitude &&
           x.endpoint_clearance == y.endpoint_clearance && x.wind_min == y.wind_min && x.wind_max == y.wind_max;
  };
  return same_forest(a.forest, b.forest) && a.name == b.name && a.seed == b.seed && a.duration == b.duration && a.gravity == b.gravity &&
         same_vehicle(a.vehicle, b.vehicle) && a.start_position == b.start_position &&
         a.goal_position == b.goal_position && a.goal_tolerance == b.goal_tolerance &&
         same_obstacles(a.obstacles, b.obstacles) && a.wind_acceleration == b.wind_acceleration &&
         a.noise_position_std == b.noise_position_std && a.noise_other_std == b.noise_other_std &&
         a.plant_substeps == b.plant_substeps && same_controller(a.controller, b.controller) &&
         a.observer.eigenvalues == b.observer.eigenvalues && a.observer.design == b.observer.design;
}

}  // namespace quadmpc
