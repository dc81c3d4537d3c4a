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
  plan_.first_stage = &region_;
  moving_ = obstacles::any_moving(obstacles);
  if (moving_)
    stages_.resize(static_cast<std::size_t>(std::max({settings.stage1_horizon, settings.stage2_horizon, 1})));
}

const Plan& ObstaclePlanner::plan(const Eigen::Vector2d& p_hat_W, double t) {
  if (moving_) return plan_moving(p_hat_W, t);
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

const Plan& ObstaclePlanner::plan_moving(const Eigen::Vector2d& p_hat_W, double t) {
  const Eigen::Vector2d goal_xy = goal_W_.head<2>();
  plan_.switched = false;
  // One tilt per obstacle and step, the same at every stage (stage 2 too: the moving ones').
  obstacles::draw_tilts(tilt_rng_, settings_.random_tilt, static_cast<int>(obstacles_.size()), tilts_);
  if (!plan_.stage2) {
    build_stages(p_hat_W, t, settings_.stage1_horizon);
    bool inside = true;
    for (int k = 0; k < settings_.stage1_horizon && inside; ++k)
      inside = obstacles::contains(stages_[static_cast<std::size_t>(k)], goal_xy, settings_.switch_margin);
    if (inside) {  // freeze the standing cylinders' halfplanes; the moving ones stay predicted
      plan_.stage2 = true;
      plan_.switched = true;
      frozen_standing_.clear();
      for (const auto& h : stages_.front())
        if (!obstacles_[static_cast<std::size_t>(h.obstacle)].moving()) frozen_standing_.push_back(h);
    }
  }
  const int n = plan_.stage2 ? settings_.stage2_horizon : settings_.stage1_horizon;
  if (plan_.stage2) build_stages(p_hat_W, t, n);
  plan_.regions = obstacles::HorizonRegions(std::span<const obstacles::FreeRegion>(stages_.data(), static_cast<std::size_t>(n)));
  plan_.goal_W = goal_W_;
  plan_.goal_W.head<2>() = obstacles::project(stages_[static_cast<std::size_t>(n - 1)], goal_xy).point;
  plan_.first_stage = &stages_.front();
  plan_.halfplanes = stages_.front().size();
  return plan_;
}

void ObstaclePlanner::build_stages(const Eigen::Vector2d& p_hat_W, double t, int n) {
  const double inflation = settings_.inflation;
  for (int k = 1; k <= n; ++k) {
    obstacles::FreeRegion& region = stages_[static_cast<std::size_t>(k - 1)];
    const double t_k = settings_.predict_motion ? t + k * settings_.dt : t;
    if (plan_.stage2) {
      region = frozen_standing_;
      for (std::size_t i = 0; i < obstacles_.size(); ++i)
        if (obstacles_[i].moving())
          region.push_back(obstacles::tangent_halfplane(obstacles_[i].at(t_k), inflation, p_hat_W, tilts_[i],
                                                        static_cast<int>(i)));
      continue;
    }
    region.clear();
    for (std::size_t i = 0; i < obstacles_.size(); ++i) {
      const Cylinder& c = obstacles_[i];
      // A standing cylinder's halfplane is the same at every stage: computed at the first.
      region.push_back(k > 1 && !c.moving()
                           ? stages_.front()[static_cast<int>(i)]
                           : obstacles::tangent_halfplane(c.at(t_k), inflation, p_hat_W, tilts_[i], static_cast<int>(i)));
    }
  }
}

TerminalLevel ObstaclePlanner::terminal_level(const Eigen::Ref<const Eigen::VectorXd>& x_r, const InputVector& u_r) {
  if (!terminal_table_) {  // the frozen region's halfplanes, built once at the switch
    for (const auto& h : moving_ ? frozen_standing_ : region_) frozen_.push_back({h.normal, h.offset});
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
