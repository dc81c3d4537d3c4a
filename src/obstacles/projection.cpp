#include "quadmpc/obstacles/projection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace quadmpc::obstacles {

std::string_view to_string(ProjectionStatus status) {
  switch (status) {
    case ProjectionStatus::kInside: return "inside";
    case ProjectionStatus::kProjected: return "projected";
    case ProjectionStatus::kEmpty: return "empty";
  }
  return "unknown";
}

namespace {

// Two unit normals whose cross product is below this are treated as parallel.
constexpr double kParallel = 1e-12;

// Largest violation max_i (offset_i - relax - n_i' q) over the region (may be negative).
double worst_violation(const FreeRegion& region, const Eigen::Vector2d& q, double relax) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const Halfplane& h : region) worst = std::max(worst, h.offset - relax - h.normal.dot(q));
  return worst;
}

// Exact projection of goal onto {q : n_i'q >= offset_i - relax}. Returns false if no candidate
// is feasible (to kProjectionTolerance), i.e. the relaxed region is empty.
bool project_relaxed(const FreeRegion& region, const Eigen::Vector2d& goal, double relax,
                     Eigen::Vector2d& best) {
  const int m = region.size();
  double best_dist2 = std::numeric_limits<double>::infinity();
  auto consider = [&](const Eigen::Vector2d& q) {
    const double d2 = (q - goal).squaredNorm();
    if (d2 < best_dist2 && worst_violation(region, q, relax) <= kProjectionTolerance) {
      best_dist2 = d2;
      best = q;
    }
  };
  consider(goal);
  if (best_dist2 == 0.0) return true;
  // Edge interiors: the projection onto one line (only lines the goal violates can be active).
  for (int i = 0; i < m; ++i) {
    const Halfplane& h = region[i];
    const double s = h.normal.dot(goal) - (h.offset - relax);
    if (s < 0.0) consider(goal - s * h.normal);
  }
  // Vertices: intersections of two non-parallel lines.
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      const Eigen::Vector2d& a = region[i].normal;
      const Eigen::Vector2d& b = region[j].normal;
      const double det = a.x() * b.y() - a.y() * b.x();
      if (std::abs(det) < kParallel) continue;
      const double ra = region[i].offset - relax, rb = region[j].offset - relax;
      const Eigen::Vector2d q((ra * b.y() - rb * a.y()) / det, (a.x() * rb - b.x() * ra) / det);
      consider(q);
    }
  }
  return best_dist2 < std::numeric_limits<double>::infinity();
}

// t* = min_q max_i (offset_i - n_i'q) for an empty region (finite then, by Farkas). The minimum
// is attained where the active normals hold the origin in their convex hull: an antiparallel
// pair or three normals; both are enumerated.
double least_max_violation(const FreeRegion& region, const Eigen::Vector2d& goal) {
  const int m = region.size();
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](const Eigen::Vector2d& q, double t) {
    if (t < best && worst_violation(region, q, 0.0) <= t + kProjectionTolerance) best = t;
  };
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      const Eigen::Vector2d& a = region[i].normal;
      const Eigen::Vector2d& b = region[j].normal;
      if (std::abs(a.x() * b.y() - a.y() * b.x()) < kParallel && a.dot(b) < 0.0) {
        // Strip a'q >= o_i - t, -a'q >= o_j - t: t >= (o_i + o_j)/2, on the mid line.
        const double t = 0.5 * (region[i].offset + region[j].offset);
        const double mid = 0.5 * (region[i].offset - region[j].offset);
        consider(goal + (mid - a.dot(goal)) * a, t);
      }
      for (int k = j + 1; k < m; ++k) {
        Eigen::Matrix3d M;
        M << region[i].normal.transpose(), 1.0, region[j].normal.transpose(), 1.0,
            region[k].normal.transpose(), 1.0;
        const double det = M.determinant();
        if (std::abs(det) < kParallel) continue;
        const Eigen::Vector3d sol =
            M.inverse() * Eigen::Vector3d(region[i].offset, region[j].offset, region[k].offset);
        consider(sol.head<2>(), sol.z());
      }
    }
  }
  return best;
}

void fill_active(const FreeRegion& region, double relax, ProjectionResult& result) {
  result.num_active = 0;
  for (int i = 0; i < region.size(); ++i) {
    const double s = slack(region[i], result.point) + relax;
    if (std::abs(s) <= kProjectionTolerance * 10.0) result.active[result.num_active++] = i;
  }
}

}  // namespace

ProjectionResult project(const FreeRegion& region, const Eigen::Vector2d& goal) {
  ProjectionResult result;
  Eigen::Vector2d point;
  if (project_relaxed(region, goal, 0.0, point)) {
    result.point = point;
    result.status = point == goal ? ProjectionStatus::kInside : ProjectionStatus::kProjected;
    fill_active(region, 0.0, result);
  } else {
    // Empty region: minimise the largest violation, then the distance to the goal among the
    // minimisers (the region relaxed by t*, a point, segment or line).
    const double t = least_max_violation(region, goal);
    double relax = t + kProjectionTolerance;
    if (!std::isfinite(t) || !project_relaxed(region, goal, relax, point)) {
      // Cannot happen for a finite region of unit normals; keep the goal so the caller carries on.
      point = goal;
      relax = worst_violation(region, goal, 0.0);
    }
    result.point = point;
    result.status = ProjectionStatus::kEmpty;
    fill_active(region, relax, result);
  }
  result.max_violation = max_violation(region, result.point);
  result.distance = (result.point - goal).norm();
  return result;
}

}  // namespace quadmpc::obstacles
