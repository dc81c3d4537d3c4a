#include "quadmpc/planner/obstacle_planner.hpp"

#include <algorithm>

#include "quadmpc/obstacles/convexify.hpp"
#include "quadmpc/obstacles/projection.hpp"

namespace quadmpc::planner {

ObstaclePlanner::ObstaclePlanner(std::span<const Cylinder> obstacles, const Vector3& goal_W,
                                 const PlannerSettings& settings, Random tilt_rng)
    : obstacles_(obstacles), goal_W_(goal_W), settings_(settings), tilt_rng_(tilt_rng) {
  tilts_.reserve(obstacles.size());
  frozen_.reserve(obstacles.size());
  plan_.regions = obstacles::HorizonRegions(&region_);  // static obstacles: one region for all stages
}

const Plan& ObstaclePlanner::plan(const Eigen::Vector2d& p_hat_W) {
  const Eigen::Vector2d goal_xy = goal_W_.head<2>();
  plan_.switched = false;
  if (!plan_.stage2) {
    obstacles::draw_tilts(tilt_rng_, settings_.random_tilt, static_cast<int>(obstacles_.size()), tilts_);
    obstacles::convexify(obstacles_, settings_.inflation, p_hat_W, tilts_, region_);
    if (obstacles::contains(region_, goal_xy, settings_.switch_margin)) {
      plan_.stage2 = true;  // freeze the region from now on
      plan_.switched = true;
    }
  }
  plan_.goal_W = goal_W_;
  if (!plan_.stage2) plan_.goal_W.head<2>() = obstacles::project(region_, goal_xy).point;
  plan_.halfplanes = region_.size();
  return plan_;
}

TerminalLevel ObstaclePlanner::terminal_level(const Eigen::Ref<const Eigen::VectorXd>& x_r, const InputVector& u_r) {
  if (frozen_.empty()) {  // the frozen region's halfplanes, built once at the switch
    for (const auto& h : region_) frozen_.push_back({h.normal, h.offset});
    // a'P^-1 a of every row once; each step then only updates the slacks (no allocation).
    terminal_table_.emplace(settings_.P, settings_.K, settings_.max_tilt, settings_.u_lb, settings_.u_ub, frozen_);
  }
  const design::TerminalLevelTable::Level tl = terminal_table_->level(x_r, u_r);
  TerminalLevel out;
  out.c_max = tl.c_max;
  out.level = std::min(settings_.terminal_level, tl.c_max);
  if (tl.binding_index >= 0) out.binding = &terminal_table_->name(tl.binding_index);
  return out;
}

}  // namespace quadmpc::planner
