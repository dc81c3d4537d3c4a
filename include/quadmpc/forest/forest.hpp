#pragma once
// Seeded random forests with a guaranteed collision-free corridor (issue 7, "Safety at scale").
//
// The corridor is a polyline from the start (0, 0) to the goal (length, y_goal) through
// `corridor_segments - 1` interior vertices at evenly spaced x and uniform random y. Cylinders
// are drawn one at a time (radius, then centre in [0, length] x [-width/2, width/2]) and
// resampled while their inflated disk (radius + inflation) comes closer than corridor_width / 2
// to the polyline, closer than endpoint_clearance to the start or the goal, or closer than
// `spacing` to an inflated cylinder already placed. So a vehicle whose centre follows the
// polyline stays at least corridor_width / 2 outside every inflated cylinder.
#include <cstdint>
#include <vector>

#include "quadmpc/common/types.hpp"
#include "quadmpc/forest/forest_config.hpp"
#include "quadmpc/obstacles/cylinder.hpp"

namespace quadmpc::forest {

/// Stream id of the forest's draws: Random(Random::derive(seed, kForestStream)). The closed
/// loop uses streams 1 (noise), 2 (halfplane tilts) and 3 (fault injection).
inline constexpr std::uint64_t kForestStream = 4;
/// Stream of the cylinders' velocities (forest.speed), drawn after the layout so that a standing
/// forest is the same with or without motion: Random(Random::derive(seed, kForestMotionStream)).
inline constexpr std::uint64_t kForestMotionStream = 7;
/// Draws per cylinder before the generator gives up (the forest is then too dense).
inline constexpr int kAttemptsPerCylinder = 2000;

/// A generated forest, in world coordinates.
struct ForestLayout {
  std::vector<Cylinder> obstacles;
  Vector3 start_W = Vector3::Zero();  ///< [m]
  Vector3 goal_W = Vector3::Zero();   ///< [m]
  Vector3 wind_W = Vector3::Zero();   ///< [m/s^2], horizontal
  std::vector<Eigen::Vector2d> corridor;      ///< polyline vertices (x, y) [m], start to goal
  int requested_count = 0;            ///< the drawn count; obstacles.size() is less only when
                                      ///< the generator ran out of attempts
  bool complete() const { return static_cast<int>(obstacles.size()) == requested_count; }
};

/// Draws a forest from `seed`. `inflation` [m] is what the controller adds to each radius
/// (vehicle.radius + controller.obstacle_margin). Deterministic: the same arguments give the same
/// layout on every platform. Preconditions (checked by the scenario validation): finite values,
/// 0 <= count_min <= count_max, 0 < radius_min <= radius_max, corridor_segments >= 1.
ForestLayout generate_forest(const ForestConfig& config, std::uint64_t seed, double inflation);

/// Distance [m] from p to the polyline (a single vertex is a point).
double distance_to_polyline(const std::vector<Eigen::Vector2d>& polyline, const Eigen::Vector2d& p);

}  // namespace quadmpc::forest
