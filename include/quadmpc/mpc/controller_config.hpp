#pragma once
// The controller.* keys: the two-stage MPC's period, horizons, weights and bounds, the obstacle
// handling's margins, and the solver it uses.
#include "quadmpc/common/fields.hpp"
#include "quadmpc/model/discretization.hpp"
#include "quadmpc/solvers/solver_config.hpp"

namespace quadmpc {

/// Largest horizon of either stage [steps].
inline constexpr int kMaxHorizon = 200;

/// Which controller the loop runs (controller.type).
enum class ControllerKind {
  kMpc,  ///< the two-stage MPC (the paper's)
  kLqr,  ///< the LQR law about the selected target, no obstacle handling (a baseline)
  kNmpc, ///< nonlinear MPC by real-time iteration on the 12-state rigid body (controller.nmpc.*)
};

template <>
struct EnumNames<ControllerKind> {
  static constexpr std::array<std::pair<std::string_view, ControllerKind>, 3> kNames{
      {{"mpc", ControllerKind::kMpc}, {"lqr", ControllerKind::kLqr}, {"nmpc", ControllerKind::kNmpc}}};
};

/// The controller's linear model (controller.model, docs/model.md).
enum class ControllerModel {
  kPaper,  ///< 10 states, yaw dropped, zero yaw torque (the paper's)
  kFull,   ///< 12 states with psi and r, yaw torque free, yaw regulated to goal.yaw
};

template <>
struct EnumNames<ControllerModel> {
  static constexpr std::array<std::pair<std::string_view, ControllerModel>, 2> kNames{
      {{"paper", ControllerModel::kPaper}, {"full", ControllerModel::kFull}}};
};

/// The paper's weights, shaped so the x-y sweep is one key (controller.weights.position_xy).
/// Q = diag(xy, xy, z, v, v, v, angle, angle, rate, rate), R = input * I4.
struct Weights {
  double position_xy = 1.0;   ///< [1/m^2]
  double position_z = 1.0;    ///< [1/m^2]
  double velocity = 1.0;      ///< [s^2/m^2]
  double angle = 1.0;         ///< [1/rad^2] roll, pitch
  double angular_rate = 1.0;  ///< [s^2/rad^2] roll, pitch rates
  double yaw = 1000.0;        ///< [1/rad^2] psi (controller.model: full)
  double yaw_rate = 1.0;      ///< [s^2/rad^2] r (controller.model: full)
  double input = 0.02;        ///< [1/N^2] rotor force deviation

  /// The controller.weights.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& w) {
    a.number("position_xy", w.position_xy,
             {.unit = "1/m^2", .check = Check::non_negative(), .doc = "Q weight on x and y (the paper sweeps 1, 10, 100)"});
    a.number("position_z", w.position_z, {.unit = "1/m^2", .check = Check::non_negative(), .doc = "Q weight on z"});
    a.number("velocity", w.velocity, {.unit = "s^2/m^2", .check = Check::non_negative(), .doc = "Q weight on vx, vy, vz"});
    a.number("angle", w.angle, {.unit = "1/rad^2", .check = Check::non_negative(), .doc = "Q weight on roll, pitch"});
    a.number("angular_rate", w.angular_rate,
             {.unit = "s^2/rad^2", .check = Check::non_negative(), .doc = "Q weight on roll and pitch rates"});
    a.number("yaw", w.yaw, {.unit = "1/rad^2", .check = Check::non_negative(), .doc = "Q weight on psi (controller.model: full)"});
    a.number("yaw_rate", w.yaw_rate,
             {.unit = "s^2/rad^2", .check = Check::non_negative(), .doc = "Q weight on r (controller.model: full)"});
    a.number("input", w.input,
             {.unit = "1/N^2", .check = Check::positive(), .doc = "R = input * I4, on the rotor force deviation"});
  }
};

/// How the nonlinear MPC solves its NLP each control period (controller.nmpc.solver).
enum class NmpcSolver {
  kRti,    ///< Gauss-Newton SQP, controller.nmpc.iterations QPs per period (1: the real-time iteration)
  kIpopt,  ///< the NLP solved to convergence by Ipopt (exact Hessian): the reference
};

template <>
struct EnumNames<NmpcSolver> {
  static constexpr std::array<std::pair<std::string_view, NmpcSolver>, 2> kNames{
      {{"rti", NmpcSolver::kRti}, {"ipopt", NmpcSolver::kIpopt}}};
};

/// The nonlinear MPC's keys (controller.nmpc.*, docs/model.md "Nonlinear MPC").
struct NmpcConfig {
  NmpcSolver solver = NmpcSolver::kRti;
  int substeps = 2;    ///< RK4 steps per control period in the prediction
  int iterations = 1;  ///< Gauss-Newton SQP iterations per control period (1: the real-time iteration)

  /// The controller.nmpc.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& n) {
    a.choice("solver", n.solver,
             {.doc = "`rti`: Gauss-Newton SQP through controller.solver's QP backend, `iterations` QPs per period "
                     "(1: the real-time iteration); `ipopt`: the NLP solved to convergence by Ipopt with its exact "
                     "Hessian each period (the reference; slow)"});
    a.integer("substeps", n.substeps,
              {.check = Check::range(1, 100), .doc = "RK4 steps per control period in the nonlinear prediction"});
    a.integer("iterations", n.iterations,
              {.check = Check::range(1, 100),
               .doc = "solver rti: Gauss-Newton SQP iterations per control period, each one QP (1 is the real-time iteration)"});
  }
};

struct ControllerConfig {
  ControllerKind type = ControllerKind::kMpc;
  ControllerModel model = ControllerModel::kPaper;
  double dt = 0.1;                                      ///< control period [s]
  Discretization discretization = Discretization::kZoh;  ///< zoh (default) or euler (paper)
  SolverKind solver = SolverKind::kRiccati;  ///< riccati (default) or ipopt (the reference)
  int stage1_horizon = 10;           ///< N1, steps
  int stage2_horizon = 30;           ///< N2, steps
  double stage2_terminal_level = 0.01;  ///< c in e'Pe <= c (paper: 0.01)
  Weights weights;
  double max_tilt = 0.5;             ///< |phi|, |theta| bound [rad]
  double obstacle_margin = 0.1;      ///< safety margin added to obstacle + vehicle radius [m]
  double random_tilt = 0.05;         ///< max |angle| of the seeded halfplane tilt [rad]
  double soft_penalty = 1000.0;      ///< exact L1 penalty on halfplane violation [1/m]
  double stage2_switch_margin = 0.05;  ///< goal must be inside the region by this much [m]
  /// Moving cylinders: each stage's halfplane at the cylinder's predicted centre (true), or every
  /// stage at its current centre (false: the standing rule refreshed each step, a baseline).
  bool predict_obstacles = true;
  int max_iterations = 100;          ///< solver iteration limit per step
  /// Divide the hover thrust by cos(phi_hat) cos(theta_hat) so a tilted vehicle still carries its
  /// weight as the linear model assumes (off in the paper; see docs/model.md, "Tilt compensation").
  bool tilt_compensation = false;
  /// controller.model full: the rate states are the Euler rates, and the rotor forces are turned
  /// into those that give the rigid body the model's Euler angle accelerations over the period
  /// (feedback linearisation of the rotation; not in the paper; docs/model.md).
  bool attitude_compensation = false;
  NmpcConfig nmpc;                   ///< controller.type: nmpc only
  FaultInjectionConfig fault_injection;  ///< off (fraction 0) unless a test asks for it

  /// The controller.* keys (common/fields.hpp).
  template <class Archive, class Self>
  static void fields(Archive& a, Self& c) {
    a.choice("type", c.type,
             {.doc = "the controller: `mpc` (the two-stage MPC, the paper's), `lqr` (u = u_r - K (x_hat - x_r) "
                     "about the selected target, clipped to the rotor bounds, no obstacle handling: a baseline) or "
                     "`nmpc` (the two-stage MPC on the 12-state nonlinear rigid body by real-time iteration: "
                     "needs controller.model: full; see controller.nmpc)"});
    a.choice("model", c.model,
             {.doc = "the linear model: `paper` (10 states, yaw dropped, the yaw torque held at zero) or `full` "
                     "(12 states with psi and r, the yaw torque free, the yaw regulated to goal.yaw; psi and r "
                     "measured with noise.other_std; weights.yaw and weights.yaw_rate weigh psi and r)"});
    a.number("dt", c.dt, {.unit = "s", .check = Check::interval(0.0, 1.0, true), .doc = "control period"});
    a.choice("discretization", c.discretization,
             {.doc = "model discretization: exact zero-order hold, or the paper's forward Euler"});
    a.choice("solver", c.solver,
             {.doc = "OCP backend: `riccati` (structure-exploiting interior point method, the default) or "
                     "`ipopt` (the general NLP solver, kept as the reference)"});
    a.group("stage1", "stage 1: time-varying constraints", [&](auto& g) {
      g.integer("horizon", c.stage1_horizon,
                {.unit = "steps", .check = Check::horizon(kMaxHorizon), .doc = "N1, time-varying stage"});
    });
    a.group("stage2", "stage 2: frozen constraints, terminal cost and set", [&](auto& g) {
      g.integer("horizon", c.stage2_horizon,
                {.unit = "steps", .check = Check::horizon(kMaxHorizon), .doc = "N2, time-invariant stage"});
      g.number("terminal_level", c.stage2_terminal_level,
               {.check = Check::positive(), .doc = "c in the terminal set e'Pe <= c",
                .note = "the loop uses min(c, c_max), c_max computed at the switch"});
    });
    a.group("weights", c.weights, "stage cost weights");
    a.number("max_tilt", c.max_tilt,
             {.unit = "rad", .check = Check::interval(0.0, 1.2, true), .doc = "bound on abs(phi), abs(theta)"});
    a.number("obstacle_margin", c.obstacle_margin,
             {.unit = "m", .check = Check::non_negative(), .doc = "added to obstacle radius + vehicle radius"});
    a.number("random_tilt", c.random_tilt,
             {.unit = "rad", .check = Check::interval(0.0, 0.5, false), .doc = "maximum seeded tilt of each halfplane normal"});
    a.number("soft_penalty", c.soft_penalty,
             {.unit = "1/m", .check = Check::positive(), .doc = "exact L1 penalty on halfplane violation"});
    a.number("stage2_switch_margin", c.stage2_switch_margin,
             {.unit = "m", .check = Check::non_negative(),
              .doc = "the goal must be this far inside the free region to switch to stage 2"});
    a.choice("predict_obstacles", c.predict_obstacles,
             {.doc = "moving cylinders: build each predicted stage's halfplane at the cylinder's centre of that "
                     "stage's time (`true`), or every stage's at its current centre (`false`: no prediction, a "
                     "baseline)"});
    a.integer("max_iterations", c.max_iterations,
              {.check = Check::range(1, 10000), .doc = "solver iteration limit per control step"});
    a.choice("tilt_compensation", c.tilt_compensation,
             {.doc = "divide the hover thrust by cos(phi_hat) cos(theta_hat) (not in the paper)"});
    a.choice("attitude_compensation", c.attitude_compensation,
             {.doc = "controller.model: full: read the rate states as the Euler rates (the measured body rates "
                     "turned by W(eta)^-1) and turn the controller's rotor forces into those whose torque gives the "
                     "rigid body the model's Euler angles at the end of each period (feedback linearisation of the "
                     "rotation, so the yaw the model regulates is the vehicle's; not in the paper)"});
    a.group("nmpc", c.nmpc, "nonlinear MPC (controller.type: nmpc)");
    a.group("fault_injection", c.fault_injection, "test aid: corrupted solves");
  }
};

}  // namespace quadmpc
