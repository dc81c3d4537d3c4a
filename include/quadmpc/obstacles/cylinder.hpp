#pragma once
// One obstacle of a scenario (the obstacles list) and the inflation every component applies to
// it, defined once.
#include <algorithm>
#include <cstddef>
#include <span>

#include "quadmpc/common/fields.hpp"

namespace quadmpc {

/// Vertical cylinder obstacle, infinite in z, moving at a constant horizontal velocity: its
/// centre at time t [s] is (cx, cy) + (vx, vy) t.
struct Cylinder {
  double cx = 0.0, cy = 0.0;  ///< centre at t = 0 [m]
  double radius = 0.0;        ///< [m]
  double vx = 0.0, vy = 0.0;  ///< velocity [m/s]

  /// The keys of one obstacles list item (common/fields.hpp); center and radius are required.
  template <class Archive, class Self>
  static void fields(Archive& a, Self& c) {
    a.numbers("center", std::array{&c.cx, &c.cy}, {.unit = "m", .doc = "centre (x, y) at t = 0"});
    a.number("radius", c.radius, {.unit = "m", .check = Check::positive(), .doc = "radius"});
    a.numbers("velocity", std::array{&c.vx, &c.vy},
              {.unit = "m/s", .doc = "velocity (vx, vy): the centre at t is center + velocity t", .optional = true});
  }
  /// Whether it moves.
  bool moving() const { return vx != 0.0 || vy != 0.0; }
  /// The same cylinder with its centre at time t [s] (a standing one is itself to the bit).
  Cylinder at(double t) const { return Cylinder{cx + vx * t, cy + vy * t, radius, vx, vy}; }
};

namespace obstacles {

/// Obstacles a scenario may hold: one halfplane row per obstacle in every stage of the OCP, whose
/// capacity (ocp::kMaxGeneral) and the free region's (kMaxHalfplanes) are this number.
inline constexpr std::size_t kMaxObstacles = 40;

/// Whether any of the cylinders moves.
inline bool any_moving(std::span<const Cylinder> cylinders) {
  return std::any_of(cylinders.begin(), cylinders.end(), [](const Cylinder& c) { return c.moving(); });
}

/// What is added to each cylinder's radius for planning and clearance [m]: the vehicle's
/// radius plus the safety margin (controller.obstacle_margin).
inline double inflation(double vehicle_radius, double obstacle_margin) {
  return vehicle_radius + obstacle_margin;
}

}  // namespace obstacles
}  // namespace quadmpc
