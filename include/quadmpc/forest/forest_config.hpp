#pragma once
// The forest.* keys of a scenario: a seeded random forest (scenarios/README.md, "Random
// forests"). Plain data, kept apart from the generator (forest.hpp) so scenario.hpp can hold it.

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
};

}  // namespace quadmpc
