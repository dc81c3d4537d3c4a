#pragma once
// Exact Euclidean projection of a goal onto the free region (the intermediate goal of
// docs/model.md), by enumeration of the 2-D candidates: the goal, its projection
// onto each line, each pairwise vertex. In 2-D the minimiser is always one of them, so the
// answer is exact (no iteration, no tolerance on optimality).
#include <array>
#include <string_view>

#include <Eigen/Core>

#include "quadmpc/obstacles/free_region.hpp"

namespace quadmpc::obstacles {

enum class ProjectionStatus {
  kInside,     ///< the goal satisfies every halfplane: point == goal
  kProjected,  ///< point is the closest point of the (non-empty) region to the goal
  kEmpty,      ///< the region is empty: point is the least-violating point closest to the goal
};
std::string_view to_string(ProjectionStatus status);

struct ProjectionResult {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< [m]
  ProjectionStatus status = ProjectionStatus::kInside;
  /// Indices into the region of the halfplanes active at point (|slack| within tolerance; for
  /// kEmpty, those violated by max_violation).
  std::array<int, kMaxHalfplanes> active{};
  int num_active = 0;
  double max_violation = 0.0;  ///< max_i (offset_i - normal_i' point), floored at 0 [m]
  double distance = 0.0;       ///< |point - goal| [m]
};

/// Feasibility tolerance [m] used to accept candidate points and to list active halfplanes.
inline constexpr double kProjectionTolerance = 1e-9;

/// Closest point of region to goal (x-y) [m]. With an empty region: the points minimising the
/// largest violation t* = min_q max_i (offset_i - normal_i' q) form a convex set; returns its
/// point closest to goal (also exact: t* is attained at a triple vertex or an antiparallel pair).
/// Cost: O(m^2) candidates times m checks, m <= kMaxHalfplanes (O(m^3) triples when empty).
ProjectionResult project(const FreeRegion& region, const Eigen::Vector2d& goal);

}  // namespace quadmpc::obstacles
