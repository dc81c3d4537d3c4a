#pragma once
// One simulation run: the components' config structs aggregated, with the keys that belong to no
// single component. Every key is declared once, in the `fields` of the struct that owns it
// (common/fields.hpp); that declaration drives the loader, the resolved YAML, equality, the
// validation of one-field constraints, `quadmpc schema` and the key table of scenarios/README.md.
// The defaults reproduce the paper's undisturbed setup.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "quadmpc/common/fields.hpp"
#include "quadmpc/common/types.hpp"
#include "quadmpc/forest/forest_config.hpp"
#include "quadmpc/mpc/controller_config.hpp"
#include "quadmpc/observer/observer_config.hpp"
#include "quadmpc/obstacles/cylinder.hpp"
#include "quadmpc/plant/plant_config.hpp"
#include "quadmpc/plant/vehicle.hpp"
#include "quadmpc/wind/wind.hpp"

namespace quadmpc {

/// Most control steps one flight may take (duration / controller.dt): a bound the validation
/// enforces, so a typo in either key is an error rather than a run that never ends.
inline constexpr long long kMaxControlSteps = 1'000'000;

struct Scenario {
  std::string name = "paper_forest";
  std::uint64_t seed = 1;
  double duration = 30.0;   ///< simulated time [s]
  double gravity = 9.81;    ///< [m/s^2]
  VehicleParams vehicle;
  Vector3 start_position{0.0, 0.0, 1.0};  ///< [m]
  Vector3 goal_position{10.0, 0.0, 1.0};  ///< [m]
  double goal_tolerance = 0.05;           ///< [m] reached when |p - goal| below this
  double goal_yaw = 0.0;                  ///< [rad] the yaw the full model regulates to
  std::vector<Cylinder> obstacles;
  WindConfig wind;                        ///< the disturbance model
  double noise_position_std = 0.0;        ///< [m] on x, y, z
  double noise_other_std = 0.0;           ///< on the other 7 measured states (SI units)
  PlantConfig plant;                      ///< the simulated vehicle and its rotors
  ControllerConfig controller;
  ObserverConfig observer;
  /// Random forest: when enabled, the loader draws obstacles, start, goal and wind from `seed`
  /// and writes them into the fields above (then sets enabled to false; see forest/forest.hpp).
  ForestConfig forest;

  /// Every top-level key, in the order of the resolved YAML (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& s) {
    a.text("name", s.name, {.doc = "run name", .note = "non-empty, one line"});
    a.integer("seed", s.seed, {.doc = "drives every random draw (noise, halfplane tilts, forests, faults)"});
    a.number("duration", s.duration, {.unit = "s", .check = Check::positive(), .doc = "simulated time"});
    a.number("gravity", s.gravity, {.unit = "m/s^2", .check = Check::positive(), .doc = "gravitational acceleration g"});
    a.group("vehicle", s.vehicle, "the vehicle the controller is designed for (and the plant flies, unless plant.vehicle.* says otherwise)");
    a.group("start", "where the flight starts", [&](auto& g) {
      g.numbers("position", vector_fields(s.start_position),
                {.unit = "m", .doc = "initial position (at rest, level)", .note = "outside every inflated obstacle"});
    });
    a.group("goal", "where the flight ends", [&](auto& g) {
      g.numbers("position", vector_fields(s.goal_position),
                {.unit = "m", .doc = "final goal", .note = "outside every inflated obstacle"});
      g.number("tolerance", s.goal_tolerance,
               {.unit = "m", .check = Check::positive(), .doc = "goal reached when the distance to it is below this"});
      g.number("yaw", s.goal_yaw,
               {.unit = "rad", .check = Check::interval(-3.141592653589793, 3.141592653589793, false),
                .doc = "the yaw the MPC regulates to and linearizes at (controller.model: full)",
                .note = "0 unless controller.model is full"});
    });
    a.list("obstacles", s.obstacles,
           {.unit = "m", .doc = "vertical cylinders, infinite in z",
            .note = "(the OCP's halfplane rows per stage); `center` and `radius` required in each",
            .default_note = "(paper.yaml: 6 cylinders)", .max_items = obstacles::kMaxObstacles});
    a.group("wind", s.wind, "the disturbance");
    a.group("noise", "measurement noise", [&](auto& g) {
      g.number("position_std", s.noise_position_std,
               {.unit = "m", .check = Check::non_negative(), .doc = "measurement noise std on x, y, z (paper: 0.05)"});
      g.number("other_std", s.noise_other_std,
               {.check = Check::non_negative(),
                .doc = "measurement noise std on the other 7 measured states, in the SI unit of each (paper: 0.001)"});
    });
    a.group("plant", s.plant, "the simulated vehicle");
    a.group("controller", s.controller, "the two-stage MPC");
    a.group("observer", s.observer, "the observer of state and wind");
    a.group("forest", s.forest, "random forest");
  }

  /// Control steps of the flight: floor(duration / controller.dt), to within 1e-9 of a step.
  double control_steps() const { return std::floor(duration / controller.dt + 1e-9); }

 private:
  template <class V>
  static auto vector_fields(V& v) { return std::array{&v[0], &v[1], &v[2]}; }
};

}  // namespace quadmpc
