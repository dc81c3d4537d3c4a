#include "quadmpc/obstacles/convexify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace quadmpc::obstacles {

namespace {
// Below this distance [m] from a centre the direction (p - c)/|p - c| is undefined.
constexpr double kDegenerateDistance = 1e-12;
}  // namespace

void convexify(std::span<const Cylinder> obstacles, double inflation, const Eigen::Vector2d& p_W,
               std::span<const double> tilts, FreeRegion& out) {
  if (obstacles.size() > static_cast<std::size_t>(kMaxHalfplanes)) {
    throw std::invalid_argument("convexify: at most " + std::to_string(kMaxHalfplanes) +
                                " obstacles are supported, got " +
                                std::to_string(obstacles.size()));
  }
  if (!tilts.empty() && tilts.size() != obstacles.size()) {
    throw std::invalid_argument("convexify: expected " + std::to_string(obstacles.size()) +
                                " tilt angles (one per obstacle) or none, got " +
                                std::to_string(tilts.size()));
  }
  out.clear();
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    out.push_back(tangent_halfplane(obstacles[i], inflation, p_W, tilts.empty() ? 0.0 : tilts[i], static_cast<int>(i)));
}

Halfplane tangent_halfplane(const Cylinder& cyl, double inflation, const Eigen::Vector2d& p_W, double tilt,
                            int index) {
  const Eigen::Vector2d c(cyl.cx, cyl.cy);
  const Eigen::Vector2d d = p_W - c;
  const double dist = d.norm();
  Eigen::Vector2d n = dist < kDegenerateDistance ? Eigen::Vector2d::UnitX().eval() : (d / dist).eval();
  if (tilt != 0.0) {
    const double ca = std::cos(tilt), sa = std::sin(tilt);
    n = Eigen::Vector2d(ca * n.x() - sa * n.y(), sa * n.x() + ca * n.y());
    n.normalize();  // keep unit length to the last bit
  }
  Halfplane h;
  h.normal = n;
  h.offset = n.dot(c) + cyl.radius + inflation;
  h.obstacle = index;
  return h;
}

void draw_tilts(Random& rng, double max_tilt, int count, std::vector<double>& out) {
  out.resize(static_cast<std::size_t>(std::max(count, 0)));
  for (double& t : out) t = rng.uniform(-max_tilt, max_tilt);
}

double clearance(std::span<const Cylinder> obstacles, double inflation, const Eigen::Vector2d& p_W, double t) {
  double best = std::numeric_limits<double>::infinity();
  for (const Cylinder& cyl : obstacles) {
    const Cylinder now = cyl.at(t);
    best = std::min(best, (p_W - Eigen::Vector2d(now.cx, now.cy)).norm() - (now.radius + inflation));
  }
  return best;
}

}  // namespace quadmpc::obstacles
