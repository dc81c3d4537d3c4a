// Scenario loader: the default scenario, the round trip, and every accepted input form.
#include <cmath>
#include <fstream>
#include <iterator>
#include <ostream>

#include <gtest/gtest.h>

#include "quadmpc/scenario/loader.hpp"

namespace quadmpc {

// Readable failures: gtest prints a Scenario as its YAML.
void PrintTo(const Scenario& s, std::ostream* os) { *os << "\n" << to_yaml(s); }

namespace {

const std::string kPaperPath = std::string(QUADMPC_SOURCE_DIR) + "/scenarios/paper.yaml";

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Scenario load(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return load_scenario_string(yaml, "test.yaml", overrides);
}

/// Every field away from its default, with awkward doubles and a complex pole pair.
Scenario everything_changed() {
  Scenario s;
  s.name = "odd \"name\" \\ with: colon, # hash and caf\xc3\xa9";
  s.seed = 18446744073709551615u;
  s.duration = 12.5;
  s.gravity = 9.80665;
  s.vehicle.mass = 0.1 + 0.2;  // 0.30000000000000004
  s.vehicle.arm_length = 1.0 / 3.0;
  s.vehicle.inertia = Vector3(1e-300, 2.5e-3, 4.9406564584124654e-324 * 1e10);
  s.vehicle.yaw_moment_coefficient = 0.0;
  s.vehicle.radius = 0.25;
  s.start_position = Vector3(-1.0, -0.0, 1e6);
  s.goal_position = Vector3(20.0, 3.0, 2.0);
  s.goal_tolerance = 0.1;
  s.obstacles = {{5.0, 1.0, 0.5}, {-3.25, 7.0, 1.0 / 7.0}};
  s.wind.acceleration = Vector3(0.5, -0.25, 0.0);
  s.noise_position_std = 0.05;
  s.noise_other_std = 0.001;
  s.plant.substeps = 1000;
  s.plant.vehicle.mass = 0.6;
  s.plant.vehicle.inertia = Vector3(1e-3, 2e-3, 3e-3);
  s.plant.rotor_time_constant = 0.02;
  s.plant.rotor_force_std = 0.01;
  s.controller.dt = 0.05;
  s.controller.discretization = Discretization::kEuler;
  s.controller.solver = SolverKind::kRiccati;
  s.controller.stage1_horizon = 5;
  s.controller.stage2_horizon = 200;
  s.controller.stage2_terminal_level = 0.02;
  s.controller.weights = {100.0, 2.0, 3.0, 4.0, 5.0, 0.5};
  s.controller.max_tilt = 1.2;
  s.controller.obstacle_margin = 0.0;
  s.controller.random_tilt = 0.5;
  s.controller.soft_penalty = 1e4;
  s.controller.stage2_switch_margin = 0.0;
  s.controller.max_iterations = 10000;
  s.observer.eigenvalues = {-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, {0.3, 0.2}, {0.3, -0.2},
                            0.6, 0.6, -0.05, -0.05, 0.999999999999};
  return s;
}

TEST(DefaultScenario, EmbeddedTextEqualsFile) {
  EXPECT_EQ(default_scenario_yaml(), read_bytes(kPaperPath))
      << "scenarios/paper.yaml and src/scenario/paper_yaml.cpp differ: copy the file into the raw string";
}

TEST(DefaultScenario, EqualsPaperFile) { EXPECT_EQ(default_scenario(), load_scenario_file(kPaperPath)); }

TEST(DefaultScenario, IsStructDefaultsPlusObstacles) {
  Scenario expected;
  expected.obstacles = {{2.5, 0.4, 0.5}, {3.6, -2.8, 0.4}, {5.0, 2.6, 0.4},
                        {6.3, -0.6, 0.6}, {8.4, 1.9, 0.3}, {9.0, -2.9, 0.5}};
  EXPECT_EQ(default_scenario(), expected);
}

TEST(DefaultScenario, ForestGeometry) {
  // Gaps of at least 1.5 m between inflated cylinders; some cut the start-goal line, none is
  // centred on it.
  const Scenario s = default_scenario();
  ASSERT_GE(s.obstacles.size(), 5u);
  ASSERT_LE(s.obstacles.size(), 7u);
  const double inflation = s.vehicle.radius + s.controller.obstacle_margin;
  int cutting_the_line = 0;
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Cylinder& a = s.obstacles[i];
    EXPECT_GE(a.radius, 0.3);
    EXPECT_LE(a.radius, 0.6);
    EXPECT_NE(a.cy, 0.0);
    if (std::abs(a.cy) < a.radius + inflation && a.cx > 0.0 && a.cx < 10.0) ++cutting_the_line;
    for (std::size_t j = i + 1; j < s.obstacles.size(); ++j) {
      const Cylinder& b = s.obstacles[j];
      EXPECT_GE(std::hypot(a.cx - b.cx, a.cy - b.cy) - a.radius - b.radius - 2 * inflation, 1.5) << i << ", " << j;
    }
  }
  EXPECT_GE(cutting_the_line, 2);
}

TEST(Load, EmptyMapIsAllDefaults) { EXPECT_EQ(load("{}"), Scenario{}); }

TEST(Load, PlantVehicleIsTheModelUnlessSet) {
  // Not set at all: each plant.vehicle.* key is its vehicle.* key.
  Scenario s = load("vehicle:\n  mass: 0.6\n  inertia: [1e-3, 2e-3, 3e-3]\n  yaw_moment_coefficient: 0.02\n");
  EXPECT_EQ(s.plant.vehicle.mass, 0.6);
  EXPECT_EQ(s.plant.vehicle.inertia, Vector3(1e-3, 2e-3, 3e-3));
  EXPECT_EQ(s.plant.vehicle.yaw_moment_coefficient, 0.02);
  EXPECT_EQ(s.plant.vehicle.arm_length, s.vehicle.arm_length);
  // A key set in the file, or by --set (one list element), is the plant's own; the rest follow.
  s = load("vehicle: {mass: 0.6, arm_length: 0.3, inertia: [1e-3, 2e-3, 3e-3]}\nplant:\n  vehicle:\n    mass: 0.72\n",
           {"plant.vehicle.inertia.1=5e-3", "vehicle.inertia.2=4e-3"});
  EXPECT_EQ(s.vehicle.mass, 0.6);
  EXPECT_EQ(s.plant.vehicle.mass, 0.72);
  EXPECT_EQ(s.plant.vehicle.arm_length, 0.3);
  EXPECT_EQ(s.plant.vehicle.inertia, Vector3(1e-3, 5e-3, 4e-3));
  // The resolved YAML states the plant's keys, and reloads to the same scenario.
  EXPECT_EQ(load(to_yaml(s)), s);
  EXPECT_NE(to_yaml(s).find("    mass: 0.72\n"), std::string::npos);
}

TEST(Load, IntegersAcceptedForDoubles) {
  const Scenario s = load("duration: 30\ngoal:\n  position: [10, 0, 1]\n  tolerance: 1\n");
  EXPECT_EQ(s.duration, 30.0);
  EXPECT_EQ(s.goal_tolerance, 1.0);
}

TEST(Load, NumberForms) {
  const Scenario s = load("duration: +1.5e1\ngravity: 9.\nvehicle: {mass: .5, radius: 0}\nseed: 007\n");
  EXPECT_EQ(s.duration, 15.0);
  EXPECT_EQ(s.gravity, 9.0);
  EXPECT_EQ(s.vehicle.mass, 0.5);
  EXPECT_EQ(s.vehicle.radius, 0.0);
  EXPECT_EQ(s.seed, 7u);
}

TEST(Load, MapsMergeIntoDefaults) {
  const Scenario s = load("controller:\n  weights:\n    position_xy: 100\n");
  Scenario expected;
  expected.controller.weights.position_xy = 100.0;
  EXPECT_EQ(s, expected);
}

TEST(Load, QuotedAndPlainStringsAndEnums) {
  const Scenario s = load("name: 'my run'\ncontroller: {discretization: \"euler\", solver: riccati}\n");
  EXPECT_EQ(s.name, "my run");
  EXPECT_EQ(s.controller.discretization, Discretization::kEuler);
  EXPECT_EQ(s.controller.solver, SolverKind::kRiccati);
}

TEST(Load, ComplexEigenvaluesAndCrLf) {
  const Scenario s = load(
      "observer:\r\n  eigenvalues: [-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, [0.3, 0.2], [0.3, -0.2],"
      " 0.6, 0.6, -0.05, -0.05, [-0.05, 0]]\r\n");
  EXPECT_EQ(s.observer.eigenvalues[6], std::complex<double>(0.3, 0.2));
  EXPECT_EQ(s.observer.eigenvalues[7], std::complex<double>(0.3, -0.2));
  EXPECT_EQ(s.observer.eigenvalues[12], std::complex<double>(-0.05, 0.0));
}

TEST(RoundTrip, Defaults) {
  EXPECT_EQ(load(to_yaml(Scenario{})), Scenario{});
  EXPECT_EQ(load(to_yaml(default_scenario())), default_scenario());
}

TEST(RoundTrip, EveryFieldChanged) {
  const Scenario s = everything_changed();
  ASSERT_NO_THROW(validate_scenario(s, "code"));
  const std::string yaml = to_yaml(s);
  const Scenario back = load(yaml);
  EXPECT_EQ(back, s) << yaml;
  EXPECT_EQ(to_yaml(back), yaml);
  EXPECT_FALSE(back == Scenario{});
}

TEST(RoundTrip, WritesEveryKey) {
  const std::string yaml = to_yaml(Scenario{});
  for (const char* key :
       {"name:", "seed:", "duration:", "gravity:", "vehicle:", "mass:", "arm_length:", "inertia:",
        "yaw_moment_coefficient:", "radius:", "start:", "position:", "goal:", "tolerance:", "obstacles: []",
        "wind:", "acceleration:", "noise:", "position_std:", "other_std:", "plant:", "substeps:",
        "controller:", "dt:", "discretization: zoh", "solver: riccati", "stage1:", "horizon:", "stage2:",
        "terminal_level:", "weights:", "position_xy:", "position_z:", "velocity:", "angle:",
        "angular_rate:", "input:", "max_tilt:", "obstacle_margin:", "random_tilt:", "soft_penalty:",
        "stage2_switch_margin:", "max_iterations:", "observer:", "eigenvalues:"})
    EXPECT_NE(yaml.find(key), std::string::npos) << key;
}

TEST(Load, ObstacleVelocityIsOptionalAndWrittenOnlyWhenSet) {
  // velocity may be left out (a cylinder that stands still); set, it loads, equality sees it, and
  // the resolved YAML writes it back; at zero it is left out, so static scenarios read as before.
  const Scenario s = load("obstacles:\n  - {center: [1, 2], radius: 0.5}\n  - {center: [3, 4], radius: 0.4, velocity: [0.2, -0.1]}\n");
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_FALSE(s.obstacles[0].moving());
  EXPECT_TRUE(s.obstacles[1].moving());
  EXPECT_EQ(s.obstacles[1].vx, 0.2);
  EXPECT_EQ(s.obstacles[1].vy, -0.1);
  const std::string yaml = to_yaml(s);
  EXPECT_NE(yaml.find("{center: [1, 2], radius: 0.5}"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("{center: [3, 4], radius: 0.4, velocity: [0.2, -0.1]}"), std::string::npos) << yaml;
  EXPECT_EQ(load(yaml), s);
  Scenario still = s;
  still.obstacles[1].vx = still.obstacles[1].vy = 0.0;
  EXPECT_FALSE(still == s);
}

TEST(Equality, EachFieldMatters) {
  const Scenario a;
  Scenario b;
  b.controller.weights.angular_rate = 2.0;
  EXPECT_FALSE(a == b);
  b = a;
  b.observer.eigenvalues[3] = {-0.03, 0.0};
  EXPECT_TRUE(a == b);
  b.obstacles.push_back({1.0, 5.0, 0.5});
  EXPECT_FALSE(a == b);
}

TEST(Overrides, ScalarListEnumAndString) {
  const Scenario s = load("{}", {"goal.position=[1,2,3]", "controller.solver=riccati", "seed=42",
                                 "name=forest 2", "controller.dt=0.05", "noise.position_std=5e-2"});
  EXPECT_EQ(s.goal_position, Vector3(1, 2, 3));
  EXPECT_EQ(s.controller.solver, SolverKind::kRiccati);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.name, "forest 2");
  EXPECT_EQ(s.controller.dt, 0.05);
  EXPECT_EQ(s.noise_position_std, 0.05);
}

TEST(Overrides, ClearAndReplaceObstacles) {
  EXPECT_TRUE(load(default_scenario_yaml(), {"obstacles=[]"}).obstacles.empty());
  const Scenario s = load(default_scenario_yaml(), {"obstacles=[{center: [5, 3], radius: 0.5}]"});
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].cy, 3.0);
}

TEST(Overrides, ListIndices) {
  const Scenario s = load(default_scenario_yaml(),
                          {"obstacles.0.radius=0.7", "obstacles.1.center.1=-3", "observer.eigenvalues.3=0.2",
                           "goal.position.2=1.5", "vehicle.inertia.2=0.01"});
  EXPECT_EQ(s.obstacles[0].radius, 0.7);
  EXPECT_EQ(s.obstacles[1].cy, -3.0);
  EXPECT_EQ(s.observer.eigenvalues[3], std::complex<double>(0.2, 0.0));
  EXPECT_EQ(s.goal_position.z(), 1.5);
  EXPECT_EQ(s.vehicle.inertia.z(), 0.01);
}

TEST(Overrides, ComplexPairByIndex) {
  const Scenario s = load("{}", {"observer.eigenvalues.8=[0.6, 0.1]", "observer.eigenvalues.9.1=-0.1"});
  EXPECT_EQ(s.observer.eigenvalues[8], std::complex<double>(0.6, 0.1));
  EXPECT_EQ(s.observer.eigenvalues[9], std::complex<double>(0.6, -0.1));
}

TEST(Overrides, MapValueMerges) {
  const Scenario s = load("controller: {weights: {velocity: 3}}", {"controller.weights={input: 0.5}"});
  EXPECT_EQ(s.controller.weights.velocity, 3.0);
  EXPECT_EQ(s.controller.weights.input, 0.5);
}

TEST(Overrides, LastOneWins) {
  EXPECT_EQ(load("seed: 1", {"seed=2", "seed=3"}).seed, 3u);
}

TEST(Overrides, ApplyBeforeValidation) {
  // The file alone is invalid; the override repairs it.
  EXPECT_EQ(load("vehicle:\n  mass: -1\n", {"vehicle.mass=1"}).vehicle.mass, 1.0);
}

TEST(Overrides, FileLoaderTakesThem) {
  EXPECT_EQ(load_scenario_file(kPaperPath, {"duration=5"}).duration, 5.0);
}

}  // namespace
}  // namespace quadmpc
