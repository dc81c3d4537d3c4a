#pragma once
// The forest.* keys of a scenario: a seeded random forest (scenarios/README.md, "Random
// forests"). Plain data, kept apart from the generator (forest.hpp) so scenario.hpp can hold it.
#include "quadmpc/common/fields.hpp"
#include "quadmpc/obstacles/cylinder.hpp"

namespace quadmpc {

/// Random forest generator settings. When `enabled`, the loader replaces the scenario's
/// obstacles, start, goal and wind by a forest drawn from the scenario's seed (forest.hpp).
struct ForestConfig {
  bool enabled = false;
  int count_min = 6, count_max = 12;          ///< number of cylinders, drawn uniformly
  double radius_min = 0.3, radius_max = 0.6;  ///< cylinder radius [m], drawn uniformly
  double spacing = 0.5;           ///< minimum gap between two inflated cylinders [m]
  double corridor_width = 1.0;    ///< width of the guaranteed clear corridor [m]
  int corridor_segments = 4;      ///< polyline segments of the corridor, start to goal
  double corridor_lateral = 1.5;  ///< max |y| of the corridor's interior vertices [m]
  double length = 10.0;           ///< goal x (start at x = 0) [m]
  double width = 10.0;            ///< obstacle centres have |y| <= width / 2 [m]
  double goal_y_min = -1.5, goal_y_max = 1.5;  ///< goal y, drawn uniformly [m]
  double altitude = 1.0;          ///< z of start and goal [m]
  double endpoint_clearance = 1.0;  ///< start/goal to inflated cylinder surface, at least [m]
  double wind_min = 0.0, wind_max = 0.0;  ///< horizontal wind magnitude [m/s^2], uniform;
                                          ///< direction uniform in [0, 2 pi)
  double speed_min = 0.0, speed_max = 0.0;  ///< cylinder speed [m/s], uniform; direction uniform

  /// The forest.* keys (common/fields.hpp). The order of each [min, max] pair is checked by the
  /// scenario validation.
  template <class Archive, class Self>
  static void fields(Archive& a, Self& f) {
    a.choice("enabled", f.enabled,
             {.doc = "draw a random forest from `seed` (below) in place of `obstacles`, `start.position`, "
                     "`goal.position` and `wind.acceleration`"});
    a.integers("count", std::array{&f.count_min, &f.count_max},
               {.check = Check::range(0, obstacles::kMaxObstacles), .doc = "number of cylinders `[min, max]`, uniform",
                .note = "min <= max"});
    a.numbers("radius", std::array{&f.radius_min, &f.radius_max},
              {.unit = "m", .check = Check::positive(), .doc = "cylinder radius `[min, max]`, uniform",
               .note = "min <= max"});
    a.number("spacing", f.spacing, {.unit = "m", .check = Check::non_negative(), .doc = "smallest gap between two inflated cylinders"});
    a.number("corridor_width", f.corridor_width,
             {.unit = "m", .check = Check::non_negative(),
              .doc = "width of the guaranteed clear corridor: the vehicle's centre on the corridor's polyline is "
                     "at least half of it outside every inflated cylinder"});
    a.integer("corridor_segments", f.corridor_segments,
              {.check = Check::range(1, 100), .doc = "segments of the corridor polyline from the start to the goal"});
    a.number("corridor_lateral", f.corridor_lateral,
             {.unit = "m", .check = Check::non_negative(),
              .doc = "the polyline's interior vertices have y uniform in [-lateral, lateral] (at evenly spaced x)"});
    a.number("length", f.length,
             {.unit = "m", .check = Check::positive(),
              .doc = "the goal's x (the start is at x = 0, y = 0); cylinder centres have x in [0, length]"});
    a.number("width", f.width,
             {.unit = "m", .check = Check::positive(), .doc = "cylinder centres have y in [-width/2, width/2]"});
    a.numbers("goal_y", std::array{&f.goal_y_min, &f.goal_y_max},
              {.unit = "m", .doc = "the goal's y `[min, max]`, uniform", .note = "min <= max"});
    a.number("altitude", f.altitude, {.unit = "m", .doc = "z of the start and of the goal"});
    a.number("endpoint_clearance", f.endpoint_clearance,
             {.unit = "m", .check = Check::non_negative(),
              .doc = "the start and the goal are at least this far outside every inflated cylinder"});
    a.numbers("wind", std::array{&f.wind_min, &f.wind_max},
              {.unit = "m/s^2", .check = Check::non_negative(),
               .doc = "horizontal wind magnitude `[min, max]`, uniform; direction uniform in [0, 2 pi); vertical wind 0",
               .note = "min <= max"});
    a.numbers("speed", std::array{&f.speed_min, &f.speed_max},
              {.unit = "m/s", .check = Check::non_negative(),
               .doc = "each cylinder's speed `[min, max]`, uniform, in a direction uniform in [0, 2 pi) (a moving "
                      "forest: the corridor is clear at t = 0 only)",
               .note = "min <= max"});
  }
};

}  // namespace quadmpc
