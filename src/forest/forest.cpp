// Random forest generation by rejection sampling around a random polyline corridor.
#include "quadmpc/forest/forest.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "quadmpc/common/random.hpp"

namespace quadmpc::forest {
namespace {

/// Uniform in [lo, hi], exactly lo when the range is empty (lo == hi).
double draw(Random& rng, double lo, double hi) { return lo == hi ? lo : rng.uniform(lo, hi); }

double distance_to_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

double distance_to_polyline(const std::vector<Eigen::Vector2d>& polyline, const Eigen::Vector2d& p) {
  if (polyline.empty()) return INFINITY;
  if (polyline.size() == 1) return (polyline.front() - p).norm();
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i)
    best = std::min(best, distance_to_segment(polyline[i], polyline[i + 1], p));
  return best;
}

ForestLayout generate_forest(const ForestConfig& c, std::uint64_t seed, double inflation) {
  Random rng(Random::derive(seed, kForestStream));
  ForestLayout f;
  // The draw order is part of the format: changing it changes every forest.
  const double goal_y = draw(rng, c.goal_y_min, c.goal_y_max);
  f.start_W = Vector3(0.0, 0.0, c.altitude);
  f.goal_W = Vector3(c.length, goal_y, c.altitude);
  f.corridor.emplace_back(0.0, 0.0);
  for (int i = 1; i < c.corridor_segments; ++i)
    f.corridor.emplace_back(c.length * i / c.corridor_segments, draw(rng, -c.corridor_lateral, c.corridor_lateral));
  f.corridor.emplace_back(c.length, goal_y);

  const double magnitude = draw(rng, c.wind_min, c.wind_max);
  const double direction = rng.uniform(0.0, 2.0 * std::numbers::pi);
  f.wind_W = Vector3(magnitude * std::cos(direction), magnitude * std::sin(direction), 0.0);

  const int span = c.count_max - c.count_min + 1;
  f.requested_count = c.count_min + std::min(span - 1, static_cast<int>(rng.uniform() * span));

  const Eigen::Vector2d start(f.start_W.x(), f.start_W.y()), goal(f.goal_W.x(), f.goal_W.y());
  for (int k = 0; k < f.requested_count; ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerCylinder && !placed; ++attempt) {
      const double radius = draw(rng, c.radius_min, c.radius_max);
      const Eigen::Vector2d centre(draw(rng, 0.0, c.length), draw(rng, -0.5 * c.width, 0.5 * c.width));
      const double inflated = radius + inflation;
      // Each test is "far enough", so a NaN (never expected) rejects the draw.
      bool ok = distance_to_polyline(f.corridor, centre) >= inflated + 0.5 * c.corridor_width &&
                (centre - start).norm() >= inflated + c.endpoint_clearance &&
                (centre - goal).norm() >= inflated + c.endpoint_clearance;
      for (std::size_t j = 0; ok && j < f.obstacles.size(); ++j) {
        const Cylinder& o = f.obstacles[j];
        ok = std::hypot(centre.x() - o.cx, centre.y() - o.cy) >= inflated + o.radius + inflation + c.spacing;
      }
      if (ok) {
        f.obstacles.push_back(Cylinder{centre.x(), centre.y(), radius});
        placed = true;
      }
    }
    if (!placed) break;  // too dense: the caller reports it (complete() is false)
  }
  if (c.speed_max > 0.0) {  // a moving forest: the same layout, each cylinder with its velocity
    Random motion(Random::derive(seed, kForestMotionStream));
    for (Cylinder& o : f.obstacles) {
      const double speed = draw(motion, c.speed_min, c.speed_max);
      const double heading = motion.uniform(0.0, 2.0 * std::numbers::pi);
      o.vx = speed * std::cos(heading);
      o.vy = speed * std::sin(heading);
    }
  }
  return f;
}

}  // namespace quadmpc::forest
