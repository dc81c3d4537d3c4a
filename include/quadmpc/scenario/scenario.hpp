#pragma once
// One simulation run, as plain structs with defaults and units (scenarios/README.md documents
// every key). The defaults reproduce the paper's undisturbed setup.
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include "quadmpc/common/types.hpp"
#include "quadmpc/forest/forest_config.hpp"
#include "quadmpc/solvers/solver_config.hpp"

namespace quadmpc {

/// Physical parameters of the "+" quadrotor. Defaults: Luukkonen (2011), "Modelling and
/// control of quadcopter" (m, l, I); yaw_moment_coefficient = b/k = 1.140e-7/2.980e-6.
struct VehicleParams {
  double mass = 0.468;                      ///< [kg]
  double arm_length = 0.225;                ///< L [m], rotor to centre
  Vector3 inertia{4.856e-3, 4.856e-3, 8.801e-3};  ///< Ixx, Iyy, Izz [kg m^2]
  double yaw_moment_coefficient = 0.0383;   ///< kappa [m]: yaw torque = kappa (F1-F2+F3-F4)
  double radius = 0.3;                      ///< [m] horizontal radius that must clear obstacles
};

/// Vertical cylinder obstacle, infinite in z.
struct Cylinder {
  double cx = 0.0, cy = 0.0;  ///< centre [m]
  double radius = 0.0;        ///< [m]
};

enum class Discretization { kEuler, kZoh };

/// The paper's weights, shaped so the x-y sweep is one key (controller.weights.position_xy).
/// Q = diag(xy, xy, z, v, v, v, angle, angle, rate, rate), R = input * I4.
struct Weights {
  double position_xy = 1.0;   ///< [1/m^2]
  double position_z = 1.0;    ///< [1/m^2]
  double velocity = 1.0;      ///< [s^2/m^2]
  double angle = 1.0;         ///< [1/rad^2] roll, pitch
  double angular_rate = 1.0;  ///< [s^2/rad^2] roll, pitch rates
  double input = 0.02;        ///< [1/N^2] rotor force deviation
};

struct ControllerConfig {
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
  int max_iterations = 100;          ///< solver iteration limit per step
  /// Divide the hover thrust by cos(phi_hat) cos(theta_hat) so a tilted vehicle still carries its
  /// weight as the linear model assumes (off in the paper; see README "Model").
  bool tilt_compensation = false;
  FaultInjectionConfig fault_injection;  ///< off (fraction 0) unless a test asks for it
};

/// How the observer gain is chosen among those that place the eigenvalues.
enum class ObserverDesignMethod {
  kPlace,      ///< SLICOT SB01BD multi-input placement on the dual (the paper's `place`)
  kDecoupled,  ///< per-axis structure: the wind estimate corrects from velocity innovations only
};

struct ObserverConfig {
  ObserverDesignMethod design = ObserverDesignMethod::kPlace;
  /// 13 desired eigenvalues of A_aug - L C_aug (paper's values); complex ones in conjugate pairs.
  std::vector<std::complex<double>> eigenvalues{-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3,
                                                0.3,  0.6,  0.6,  -0.05, -0.05, -0.05};
};

struct Scenario {
  std::string name = "paper_forest";
  std::uint64_t seed = 1;
  double duration = 30.0;   ///< simulated time [s]
  double gravity = 9.81;    ///< [m/s^2]
  VehicleParams vehicle;
  Vector3 start_position{0.0, 0.0, 1.0};  ///< [m]
  Vector3 goal_position{10.0, 0.0, 1.0};  ///< [m]
  double goal_tolerance = 0.05;           ///< [m] reached when |p - goal| below this
  std::vector<Cylinder> obstacles;
  Vector3 wind_acceleration = Vector3::Zero();  ///< constant wind [m/s^2]
  double noise_position_std = 0.0;        ///< [m] on x, y, z
  double noise_other_std = 0.0;           ///< on the other 7 measured states (SI units)
  int plant_substeps = 10;                ///< RK4 substeps per control period
  ControllerConfig controller;
  ObserverConfig observer;
  /// Random forest: when enabled, the loader draws obstacles, start, goal and wind from `seed`
  /// and writes them into the fields above (then sets enabled to false; see forest/forest.hpp).
  ForestConfig forest;
};

}  // namespace quadmpc
