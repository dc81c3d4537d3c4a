#include "quadmpc/obstacles/free_region.hpp"

#include <algorithm>

namespace quadmpc::obstacles {

bool contains(const FreeRegion& region, const Eigen::Vector2d& point, double margin) {
  for (const Halfplane& h : region) {
    if (slack(h, point) < margin) return false;
  }
  return true;
}

double max_violation(const FreeRegion& region, const Eigen::Vector2d& point) {
  double worst = 0.0;
  for (const Halfplane& h : region) worst = std::max(worst, -slack(h, point));
  return worst;
}

}  // namespace quadmpc::obstacles
