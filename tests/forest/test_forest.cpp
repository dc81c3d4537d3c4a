// Random forests: determinism per seed, the corridor is really clear, start and goal clear,
// counts, radii and spacing within their ranges; the scenario feature (forest.*) expands to a
// scenario whose resolved YAML reproduces it.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "quadmpc/common/error.hpp"
#include "quadmpc/common/random.hpp"
#include "quadmpc/forest/forest.hpp"
#include "quadmpc/scenario/loader.hpp"

namespace quadmpc {
namespace {

constexpr double kInflation = 0.4;  // vehicle.radius 0.3 + controller.obstacle_margin 0.1

ForestConfig dense_config() {
  ForestConfig c;
  c.enabled = true;
  c.count_min = 8;
  c.count_max = 14;
  c.radius_min = 0.2;
  c.radius_max = 0.6;
  c.spacing = 0.4;
  c.corridor_width = 1.2;
  c.corridor_segments = 5;
  c.corridor_lateral = 2.0;
  c.length = 12.0;
  c.width = 10.0;
  c.goal_y_min = -2.0;
  c.goal_y_max = 2.0;
  c.endpoint_clearance = 0.8;
  c.wind_min = 0.5;
  c.wind_max = 2.0;
  return c;
}

bool same(const forest::ForestLayout& a, const forest::ForestLayout& b) {
  if (a.obstacles.size() != b.obstacles.size() || a.corridor.size() != b.corridor.size()) return false;
  for (std::size_t i = 0; i < a.obstacles.size(); ++i)
    if (a.obstacles[i].cx != b.obstacles[i].cx || a.obstacles[i].cy != b.obstacles[i].cy ||
        a.obstacles[i].radius != b.obstacles[i].radius)
      return false;
  for (std::size_t i = 0; i < a.corridor.size(); ++i)
    if (a.corridor[i] != b.corridor[i]) return false;
  return a.start_W == b.start_W && a.goal_W == b.goal_W && a.wind_W == b.wind_W;
}

TEST(Forest, SameSeedSameForestOtherSeedOtherForest) {
  const ForestConfig c = dense_config();
  std::set<double> first_x;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const auto a = forest::generate_forest(c, seed, kInflation);
    const auto b = forest::generate_forest(c, seed, kInflation);
    EXPECT_TRUE(same(a, b)) << "seed " << seed;
    ASSERT_FALSE(a.obstacles.empty());
    first_x.insert(a.obstacles.front().cx);
  }
  EXPECT_EQ(first_x.size(), 50u);  // every seed a different forest
}

TEST(Forest, AMovingForestIsTheStandingLayoutWithSeededVelocities) {
  ForestConfig standing = dense_config();
  ForestConfig moving = standing;
  moving.speed_min = 0.1;
  moving.speed_max = 0.3;
  double heading_sum_x = 0.0, heading_sum_y = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const auto a = forest::generate_forest(standing, seed, kInflation);
    const auto b = forest::generate_forest(moving, seed, kInflation);
    EXPECT_TRUE(same(a, b)) << "seed " << seed;  // the motion has its own stream
    EXPECT_TRUE(same(b, forest::generate_forest(moving, seed, kInflation)));
    for (std::size_t i = 0; i < b.obstacles.size(); ++i) {
      EXPECT_FALSE(a.obstacles[i].moving());
      const double speed = std::hypot(b.obstacles[i].vx, b.obstacles[i].vy);
      EXPECT_GE(speed, 0.1 - 1e-15);
      EXPECT_LE(speed, 0.3 + 1e-15);
      heading_sum_x += b.obstacles[i].vx / speed;
      heading_sum_y += b.obstacles[i].vy / speed;
      ++n;
    }
  }
  // Directions uniform on the circle: the mean unit vector of n draws has std 1/sqrt(2n) per axis.
  ASSERT_GT(n, 200);
  EXPECT_LT(std::abs(heading_sum_x / n), 4.0 / std::sqrt(2.0 * n));
  EXPECT_LT(std::abs(heading_sum_y / n), 4.0 / std::sqrt(2.0 * n));
}

TEST(Forest, GuaranteesHoldOverManySeeds) {
  const ForestConfig c = dense_config();
  std::set<int> counts;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto f = forest::generate_forest(c, seed, kInflation);
    ASSERT_TRUE(f.complete());
    const int n = static_cast<int>(f.obstacles.size());
    counts.insert(n);
    EXPECT_GE(n, c.count_min);
    EXPECT_LE(n, c.count_max);

    // Start, goal, corridor shape.
    EXPECT_EQ(f.start_W, Vector3(0.0, 0.0, c.altitude));
    EXPECT_EQ(f.goal_W.x(), c.length);
    EXPECT_GE(f.goal_W.y(), c.goal_y_min);
    EXPECT_LE(f.goal_W.y(), c.goal_y_max);
    ASSERT_EQ(f.corridor.size(), static_cast<std::size_t>(c.corridor_segments + 1));
    EXPECT_EQ(f.corridor.front(), Eigen::Vector2d(0.0, 0.0));
    EXPECT_EQ(f.corridor.back(), Eigen::Vector2d(f.goal_W.x(), f.goal_W.y()));
    for (const auto& v : f.corridor) EXPECT_LE(std::abs(v.y()), std::max(c.corridor_lateral, std::abs(f.goal_W.y())));

    // Wind: horizontal, magnitude in range.
    EXPECT_EQ(f.wind_W.z(), 0.0);
    EXPECT_GE(f.wind_W.norm(), c.wind_min - 1e-12);
    EXPECT_LE(f.wind_W.norm(), c.wind_max + 1e-12);

    for (int i = 0; i < n; ++i) {
      const Cylinder& o = f.obstacles[i];
      EXPECT_GE(o.radius, c.radius_min);
      EXPECT_LE(o.radius, c.radius_max);
      EXPECT_GE(o.cx, 0.0);
      EXPECT_LE(o.cx, c.length);
      EXPECT_LE(std::abs(o.cy), 0.5 * c.width);
      const double inflated = o.radius + kInflation;
      // Start and goal outside the inflated obstacle, with the clearance.
      EXPECT_GE(std::hypot(o.cx - f.start_W.x(), o.cy - f.start_W.y()), inflated + c.endpoint_clearance);
      EXPECT_GE(std::hypot(o.cx - f.goal_W.x(), o.cy - f.goal_W.y()), inflated + c.endpoint_clearance);
      // Spacing between inflated cylinders.
      for (int j = 0; j < i; ++j) {
        const Cylinder& p = f.obstacles[j];
        EXPECT_GE(std::hypot(o.cx - p.cx, o.cy - p.cy) - inflated - (p.radius + kInflation), c.spacing - 1e-12);
      }
    }
    // The corridor is clear: points every 5 mm along it are at least corridor_width / 2 outside
    // every inflated cylinder (a brute-force check, independent of distance_to_polyline).
    for (std::size_t k = 0; k + 1 < f.corridor.size(); ++k) {
      const Eigen::Vector2d a = f.corridor[k], b = f.corridor[k + 1];
      const int samples = static_cast<int>(std::ceil((b - a).norm() / 0.005));
      for (int s = 0; s <= samples; ++s) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(s) / samples);
        for (const Cylinder& o : f.obstacles)
          ASSERT_GE(std::hypot(p.x() - o.cx, p.y() - o.cy) - (o.radius + kInflation), 0.5 * c.corridor_width - 1e-9)
              << "corridor point (" << p.x() << ", " << p.y() << ")";
      }
    }
  }
  EXPECT_GT(counts.size(), 5u);  // the count really is drawn
}

TEST(Forest, DistanceToPolylineMatchesSampling) {
  const std::vector<Eigen::Vector2d> line{{0, 0}, {3, 1}, {5, -2}, {9, -2}};
  Random rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2d p(rng.uniform(-2, 11), rng.uniform(-5, 5));
    double brute = INFINITY;
    for (std::size_t k = 0; k + 1 < line.size(); ++k)
      for (int s = 0; s <= 20000; ++s) brute = std::min(brute, (line[k] + (line[k + 1] - line[k]) * (s / 20000.0) - p).norm());
    EXPECT_NEAR(forest::distance_to_polyline(line, p), brute, 1e-3);
    EXPECT_LE(forest::distance_to_polyline(line, p), brute + 1e-12);
  }
  EXPECT_EQ(forest::distance_to_polyline({{1, 1}}, {4, 5}), 5.0);
}

TEST(Forest, ImpossibleForestIsReportedNotSilentlyThinned) {
  ForestConfig c = dense_config();
  c.count_min = c.count_max = 40;
  c.radius_min = c.radius_max = 1.0;
  c.length = 5.0;
  c.width = 3.0;
  const auto f = forest::generate_forest(c, 1, kInflation);
  EXPECT_FALSE(f.complete());
  EXPECT_EQ(f.requested_count, 40);
}

// ---- The scenario feature --------------------------------------------------------------------

const std::string kForestYaml =
    "name: forest_test\n"
    "seed: 5\n"
    "forest:\n"
    "  enabled: true\n"
    "  count: [4, 9]\n"
    "  radius: [0.3, 0.5]\n"
    "  wind: [0.5, 1.5]\n";

TEST(ForestScenario, ExpandsFromTheSeedAndResolvesToItself) {
  KeyLocations where;
  const Scenario s = load_scenario_string(kForestYaml, "f.yaml", {}, &where);
  EXPECT_FALSE(s.forest.enabled);
  EXPECT_GE(s.obstacles.size(), 4u);
  EXPECT_LE(s.obstacles.size(), 9u);
  const auto f = forest::generate_forest(s.forest, 5, s.vehicle.radius + s.controller.obstacle_margin);
  EXPECT_EQ(s.obstacles.size(), f.obstacles.size());
  EXPECT_EQ(s.obstacles.front().cx, f.obstacles.front().cx);
  EXPECT_EQ(s.start_position, f.start_W);
  EXPECT_EQ(s.goal_position, f.goal_W);
  EXPECT_EQ(s.wind.acceleration, f.wind_W);
  EXPECT_EQ(where.locate("obstacles").line, 4);  // generated keys point at forest.enabled

  const std::string resolved = to_yaml(s);
  EXPECT_NE(resolved.find("forest:\n  enabled: false\n"), std::string::npos);
  const Scenario again = load_scenario_string(resolved, "resolved.yaml");
  EXPECT_TRUE(again == s);
  EXPECT_EQ(to_yaml(again), resolved);

  // Same seed, same forest; a --set seed regenerates it (the Monte Carlo sweep's case).
  EXPECT_TRUE(load_scenario_string(kForestYaml, "f.yaml") == s);
  const Scenario other = load_scenario_string(kForestYaml, "f.yaml", {"seed=6"});
  EXPECT_NE(other.obstacles.front().cx, s.obstacles.front().cx);
  EXPECT_EQ(other.seed, 6u);
}

TEST(ForestScenario, OverridesApplyBeforeTheExpansion) {
  const Scenario s = load_scenario_string(kForestYaml, "f.yaml", {"forest.count=[2,2]", "forest.length=14"});
  EXPECT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.goal_position.x(), 14.0);
  // Disabled: the file's own obstacles and goal stand.
  const Scenario off = load_scenario_string(kForestYaml, "f.yaml", {"forest.enabled=false"});
  EXPECT_TRUE(off.obstacles.empty());
  EXPECT_EQ(off.goal_position, Vector3(10.0, 0.0, 1.0));
}

std::string error_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    load_scenario_string(yaml, "f.yaml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ForestScenario, BadForestKeysAreOneLineErrors) {
  EXPECT_EQ(error_of(kForestYaml, {"forest.count=[5,3]"}),
            "--set:1:17: forest.count.1: out of range (expected 5 to 40, got 3)");
  EXPECT_EQ(error_of(kForestYaml, {"forest.count=[0,41]"}),
            "--set:1:17: forest.count.1: out of range (expected 0 to 40, got 41)");
  EXPECT_EQ(error_of(kForestYaml, {"forest.radius=[0.5,0.2]"}),
            "--set:1:20: forest.radius.1: out of range (expected >= forest.radius.0 = 0.5 m, got 0.2)");
  EXPECT_EQ(error_of(kForestYaml, {"forest.radius=[0,1]"}),
            "--set:1:16: forest.radius.0: out of range (expected > 0 m, got 0)");
  EXPECT_EQ(error_of(kForestYaml, {"forest.wind=[1,.nan]"}),
            "--set:1:16: forest.wind.1: non-finite number (expected a finite number, got '.nan')");
  EXPECT_EQ(error_of(kForestYaml, {"forest.speed=[0.3,0.1]"}),
            "--set:1:19: forest.speed.1: out of range (expected >= forest.speed.0 = 0.3 m/s, got 0.1)");
  EXPECT_EQ(error_of(kForestYaml, {"forest.speed=[-0.1,0.1]"}),
            "--set:1:15: forest.speed.0: out of range (expected >= 0 m/s, got -0.1)");
  EXPECT_EQ(error_of(kForestYaml, {"forest.count=[1.5,3]"}),
            "--set:1:15: forest.count.0: wrong type (expected an integer, got '1.5')");
  EXPECT_EQ(error_of(kForestYaml, {"forest.corridor_segments=0"}),
            "--set:1:26: forest.corridor_segments: out of range (expected 1 to 100, got 0)");
  EXPECT_EQ(error_of("forest: {enabeld: true}\n"),
            "f.yaml:1:10: forest.enabeld: unknown key (expected one of enabled, count, radius, spacing, "
            "corridor_width, corridor_segments, corridor_lateral, length, width, goal_y, altitude, "
            "endpoint_clearance, wind, speed; did you mean 'enabled'?)");
  // Checked even when the forest is off: strict means strict.
  EXPECT_EQ(error_of("forest: {spacing: -1}\n"),
            "f.yaml:1:19: forest.spacing: out of range (expected >= 0 m, got -1)");
  const std::string dense = error_of(kForestYaml, {"forest.count=[40,40]", "forest.radius=[1,1]", "forest.length=4"});
  EXPECT_EQ(dense.rfind("--set:1:14: forest.count: forest too dense (expected room for 40 cylinders", 0), 0u) << dense;
}

}  // namespace
}  // namespace quadmpc
