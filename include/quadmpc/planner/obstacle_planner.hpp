#pragma once
// The obstacle planner: everything the two-stage MPC needs from the obstacles, as one component
// with its own state (paper Sec. III; docs/model.md "Obstacles" and "Two-stage MPC"). Each stage-1
// step it draws the seeded halfplane tilts, convexifies the cylinders around the estimated
// position into the free region, switches to stage 2 once the goal is inside that region by the
// switch margin, and projects the goal into the region (the intermediate goal). From the switch
// on the region is frozen, and the terminal level c = min(configured c, c_max) is computed about
// each step's target for the frozen halfplanes (design/terminal_set.hpp).
//
// Moving obstacles (docs/model.md "Moving obstacles"): when any cylinder moves, every predicted
// stage k = 1..N gets its own region, each cylinder at its centre of time t + k dt, its halfplane
// tangent on the side of the current estimate (the same tilt at every stage of a step). The
// intermediate goal is the goal projected into the last stage's region; the switch needs the
// goal inside every stage's region. Stage 2 freezes the standing cylinders' halfplanes only; the
// moving ones are predicted again every step, and the goal is projected into the last stage's
// region then too, so a cylinder crossing the goal moves the target aside until it has passed.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "quadmpc/common/random.hpp"
#include "quadmpc/common/types.hpp"
#include "quadmpc/design/terminal_set.hpp"
#include "quadmpc/obstacles/cylinder.hpp"
#include "quadmpc/obstacles/free_region.hpp"

namespace quadmpc::planner {

/// The planner's settings (from the controller keys and the design).
struct PlannerSettings {
  double inflation = 0.0;             ///< added to every cylinder's radius [m]
  double random_tilt = 0.0;           ///< largest seeded tilt of a halfplane normal [rad]
  double switch_margin = 0.0;         ///< the goal must be this far inside the region [m]
  double terminal_level = 0.0;        ///< the configured c of e'Pe <= c
  double max_tilt = 0.0;              ///< tilt bound of the terminal set's rows [rad]
  double dt = 0.1;                    ///< control period [s] (moving obstacles' predicted stages)
  int stage1_horizon = 10;            ///< N1 [steps]
  int stage2_horizon = 30;            ///< N2 [steps]
  bool predict_motion = true;         ///< false: every stage sees the cylinders at time t
  Eigen::MatrixXd P;  ///< DARE terminal weight (nx x nx, either model)
  Eigen::MatrixXd K;  ///< LQR gain of the terminal set (4 x nx)
  InputVector u_lb = InputVector::Zero(), u_ub = InputVector::Zero();  ///< input bounds [N]
};

/// What the planner hands the controller at one step.
struct Plan {
  Vector3 goal_W = Vector3::Zero();  ///< intermediate goal (stage 1) or the final goal [m]
  bool stage2 = false;
  bool switched = false;             ///< stage 2 began at this step
  obstacles::HorizonRegions regions; ///< the halfplanes of every predicted stage
  int halfplanes = 0;                ///< rows of the first predicted stage's region
  const obstacles::FreeRegion* first_stage = nullptr;  ///< that region (the one logged)
};

/// The terminal level of a stage-2 step.
struct TerminalLevel {
  double level = 0.0;                  ///< c in force: min(configured c, c_max)
  double c_max = 0.0;                  ///< largest level inside every frozen constraint
  const std::string* binding = nullptr;  ///< the constraint that sets c_max (null: none binds)
};

class ObstaclePlanner {
 public:
  /// `obstacles` must outlive the planner; `tilt_rng` is the stream of the halfplane tilts.
  ObstaclePlanner(std::span<const Cylinder> obstacles, const Vector3& goal_W, const PlannerSettings& settings,
                  Random tilt_rng);
  /// Not copyable or movable: the plan it hands out views its own region.
  ObstaclePlanner(const ObstaclePlanner&) = delete;
  ObstaclePlanner& operator=(const ObstaclePlanner&) = delete;
  /// One step at time t [s] about the estimated horizontal position p_hat_W [m].
  const Plan& plan(const Eigen::Vector2d& p_hat_W, double t);
  /// Whether any obstacle moves (then every stage has its own region).
  bool moving() const { return moving_; }
  /// Stage 2 only: the terminal level about the target (x_r, u_r). No allocation once the
  /// frozen region is non-empty.
  TerminalLevel terminal_level(const Eigen::Ref<const Eigen::VectorXd>& x_r, const InputVector& u_r);

 private:
  const Plan& plan_moving(const Eigen::Vector2d& p_hat_W, double t);
  /// Stage k's region [k = 1..n] at time t about p_hat_W: every cylinder (stage 1), or the frozen
  /// standing ones and the moving ones (stage 2).
  void build_stages(const Eigen::Vector2d& p_hat_W, double t, int n);

  std::span<const Cylinder> obstacles_;
  bool moving_ = false;
  std::vector<obstacles::FreeRegion> stages_;  ///< moving obstacles: region of stage k at k - 1
  obstacles::FreeRegion frozen_standing_;      ///< moving obstacles: the standing ones' halfplanes at the switch
  Vector3 goal_W_;
  PlannerSettings settings_;
  Random tilt_rng_;
  std::vector<double> tilts_;
  obstacles::FreeRegion region_;
  std::vector<design::PositionHalfplane> frozen_;
  std::optional<design::TerminalLevelTable> terminal_table_;  ///< for frozen_, from the switch on
  Plan plan_;
};

}  // namespace quadmpc::planner
