// Convexification: tangency, drone-side feasibility, exclusion of the obstacle under tilts,
// clearance, and determinism of the seeded tilts.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "quadmpc/obstacles/convexify.hpp"

namespace quadmpc::obstacles {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A seeded random forest of cylinders around the origin.
std::vector<Cylinder> random_forest(Random& rng, int count) {
  std::vector<Cylinder> obs;
  for (int i = 0; i < count; ++i) {
    obs.push_back({rng.uniform(-8.0, 8.0), rng.uniform(-8.0, 8.0), rng.uniform(0.2, 1.0)});
  }
  return obs;
}

TEST(Convexify, HalfplaneIsTangentToInflatedCircleAndUnitNormal) {
  Random rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<Cylinder> obs = random_forest(rng, 6);
    const double inflation = 0.4;
    const Eigen::Vector2d p(rng.uniform(-10, 10), rng.uniform(-10, 10));
    std::vector<double> tilts;
    draw_tilts(rng, 0.3, 6, tilts);
    FreeRegion region;
    convexify(obs, inflation, p, tilts, region);
    ASSERT_EQ(region.size(), 6);
    for (int i = 0; i < region.size(); ++i) {
      const Halfplane& h = region[i];
      EXPECT_EQ(h.obstacle, i);
      EXPECT_NEAR(h.normal.norm(), 1.0, 1e-15);
      const Eigen::Vector2d c(obs[i].cx, obs[i].cy);
      const double ri = obs[i].radius + inflation;
      // Signed distance from the centre to the line n'q = offset equals -r_i: the centre is on
      // the excluded side at exactly the inflated radius, so the line touches the circle once.
      EXPECT_NEAR(slack(h, c), -ri, 1e-12);
      // The touching point c + r_i n is on the line; every other circle point is strictly
      // on the excluded side.
      EXPECT_NEAR(slack(h, c + ri * h.normal), 0.0, 1e-12);
      for (int k = 1; k < 64; ++k) {
        const double a = 2.0 * kPi * k / 64.0;
        const double ca = std::cos(a), sa = std::sin(a);
        const Eigen::Vector2d dir(ca * h.normal.x() - sa * h.normal.y(),
                                  sa * h.normal.x() + ca * h.normal.y());
        EXPECT_LT(slack(h, c + ri * dir), 0.0);
      }
    }
  }
}

TEST(Convexify, UntiltedDirectionPointsAtTheDrone) {
  const std::vector<Cylinder> obs{{2.0, 1.0, 0.5}};
  FreeRegion region;
  convexify(obs, 0.3, Eigen::Vector2d(2.0, 4.0), {}, region);
  ASSERT_EQ(region.size(), 1);
  EXPECT_NEAR(region[0].normal.x(), 0.0, 1e-15);
  EXPECT_NEAR(region[0].normal.y(), 1.0, 1e-15);
  EXPECT_NEAR(region[0].offset, 1.0 + 0.8, 1e-15);
}

TEST(Convexify, DroneOutsideAllObstaclesSatisfiesEveryHalfplane) {
  Random rng(11);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::vector<Cylinder> obs = random_forest(rng, 10);
    const Eigen::Vector2d p(rng.uniform(-10, 10), rng.uniform(-10, 10));
    const double inflation = 0.4;
    if (clearance(obs, inflation, p) <= 0.0) continue;
    FreeRegion region;
    convexify(obs, inflation, p, {}, region);
    // Untilted: the slack of each halfplane is exactly the distance to the inflated surface.
    for (int i = 0; i < region.size(); ++i) {
      const Eigen::Vector2d c(obs[i].cx, obs[i].cy);
      EXPECT_NEAR(slack(region[i], p), (p - c).norm() - obs[i].radius - inflation, 1e-12);
    }
    EXPECT_TRUE(contains(region, p));
    EXPECT_TRUE(contains(region, p, clearance(obs, inflation, p) - 1e-12));
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(Convexify, TiltedHalfplanesStillExcludeTheirObstacles) {
  Random rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const std::vector<Cylinder> obs = random_forest(rng, 5);
    const Eigen::Vector2d p(rng.uniform(-10, 10), rng.uniform(-10, 10));
    const double inflation = 0.4;
    std::vector<double> tilts;
    draw_tilts(rng, 1.2, 5, tilts);  // even large tilts
    FreeRegion region;
    convexify(obs, inflation, p, tilts, region);
    for (int i = 0; i < region.size(); ++i) {
      const Eigen::Vector2d c(obs[i].cx, obs[i].cy);
      const double ri = obs[i].radius + inflation;
      for (int k = 0; k < 200; ++k) {
        // Uniform sample strictly inside the inflated disk.
        const double rho = ri * std::sqrt(rng.uniform()) * (1.0 - 1e-9);
        const double a = rng.uniform(0.0, 2.0 * kPi);
        const Eigen::Vector2d q = c + rho * Eigen::Vector2d(std::cos(a), std::sin(a));
        EXPECT_LT(slack(region[i], q), 0.0);
      }
    }
  }
}

TEST(Convexify, SmallTiltKeepsDroneFeasibleWithEnoughClearance) {
  // With tilt a, the drone's slack is |p - c| cos(a) - r_i: positive whenever cos(a) > r_i/|p-c|.
  const std::vector<Cylinder> obs{{0.0, 0.0, 1.0}};
  const Eigen::Vector2d p(3.0, 0.0);
  const std::vector<double> tilts{0.2};
  FreeRegion region;
  convexify(obs, 0.5, p, tilts, region);
  EXPECT_NEAR(slack(region[0], p), 3.0 * std::cos(0.2) - 1.5, 1e-14);
  EXPECT_NEAR(region[0].normal.x(), std::cos(0.2), 1e-15);
  EXPECT_NEAR(region[0].normal.y(), std::sin(0.2), 1e-15);  // counter-clockwise
}

TEST(Convexify, DegenerateDroneAtCentreUsesPlusX) {
  const std::vector<Cylinder> obs{{1.0, 2.0, 0.5}};
  FreeRegion region;
  convexify(obs, 0.25, Eigen::Vector2d(1.0, 2.0), {}, region);
  ASSERT_EQ(region.size(), 1);
  EXPECT_EQ(region[0].normal, Eigen::Vector2d::UnitX());
  EXPECT_DOUBLE_EQ(region[0].offset, 1.75);
  EXPECT_TRUE(std::isfinite(region[0].offset));
}

TEST(Convexify, RejectsBadInput) {
  std::vector<Cylinder> many(kMaxHalfplanes + 1, Cylinder{0.0, 0.0, 1.0});
  FreeRegion region;
  EXPECT_THROW(convexify(many, 0.1, Eigen::Vector2d(5, 5), {}, region), std::invalid_argument);
  const std::vector<Cylinder> two(2, Cylinder{0.0, 0.0, 1.0});
  const std::vector<double> one_tilt{0.1};
  EXPECT_THROW(convexify(two, 0.1, Eigen::Vector2d(5, 5), one_tilt, region),
               std::invalid_argument);
  // Exactly at capacity is fine.
  std::vector<Cylinder> full(kMaxHalfplanes, Cylinder{0.0, 0.0, 1.0});
  convexify(full, 0.1, Eigen::Vector2d(5, 5), {}, region);
  EXPECT_EQ(region.size(), kMaxHalfplanes);
}

TEST(Convexify, ClearanceValues) {
  const std::vector<Cylinder> obs{{0.0, 0.0, 1.0}, {5.0, 0.0, 0.5}};
  EXPECT_DOUBLE_EQ(clearance(obs, 0.25, Eigen::Vector2d(3.0, 0.0)), 2.0 - 0.75);  // nearer: #2
  EXPECT_DOUBLE_EQ(clearance(obs, 0.25, Eigen::Vector2d(4.0, 0.0)), 1.0 - 0.75);
  EXPECT_DOUBLE_EQ(clearance(obs, 0.25, Eigen::Vector2d(0.0, 0.5)), 0.5 - 1.25);  // collision
  EXPECT_DOUBLE_EQ(clearance(obs, 0.0, Eigen::Vector2d(0.0, 4.0)), 3.0);
  EXPECT_EQ(clearance({}, 0.25, Eigen::Vector2d(0.0, 0.0)),
            std::numeric_limits<double>::infinity());
}

TEST(Convexify, DrawTiltsIsDeterministicAndBounded) {
  Random a(42), b(42), c(43);
  std::vector<double> ta, tb, tc;
  draw_tilts(a, 0.05, 25, ta);
  draw_tilts(b, 0.05, 25, tb);
  draw_tilts(c, 0.05, 25, tc);
  ASSERT_EQ(ta.size(), 25u);
  EXPECT_EQ(ta, tb);
  EXPECT_NE(ta, tc);
  for (double t : ta) {
    EXPECT_GE(t, -0.05);
    EXPECT_LT(t, 0.05);
  }
  // Same as drawing the uniforms by hand from the project's generator.
  Random d(42);
  for (double t : ta) EXPECT_EQ(t, d.uniform(-0.05, 0.05));
  // The next call continues the stream.
  draw_tilts(a, 0.05, 3, ta);
  EXPECT_EQ(ta.size(), 3u);
  EXPECT_EQ(ta[0], d.uniform(-0.05, 0.05));
}

}  // namespace
}  // namespace quadmpc::obstacles
