#pragma once
// One obstacle of a scenario (the obstacles list) and the inflation every component applies to
// it, defined once.
#include <cstddef>

#include "quadmpc/common/fields.hpp"

namespace quadmpc {

/// Vertical cylinder obstacle, infinite in z.
struct Cylinder {
  double cx = 0.0, cy = 0.0;  ///< centre [m]
  double radius = 0.0;        ///< [m]

  /// The keys of one obstacles list item (common/fields.hpp); both are required.
  template <class Archive, class Self>
  static void fields(Archive& a, Self& c) {
    a.numbers("center", std::array{&c.cx, &c.cy}, {.unit = "m", .doc = "centre (x, y)"});
    a.number("radius", c.radius, {.unit = "m", .check = Check::positive(), .doc = "radius"});
  }
};

namespace obstacles {

/// Obstacles a scenario may hold: one halfplane row per obstacle in every stage of the OCP, whose
/// capacity (ocp::kMaxGeneral) and the free region's (kMaxHalfplanes) are this number.
inline constexpr std::size_t kMaxObstacles = 40;

/// What is added to each cylinder's radius for planning and clearance [m]: the vehicle's
/// radius plus the safety margin (controller.obstacle_margin).
inline double inflation(double vehicle_radius, double obstacle_margin) {
  return vehicle_radius + obstacle_margin;
}

}  // namespace obstacles
}  // namespace quadmpc
