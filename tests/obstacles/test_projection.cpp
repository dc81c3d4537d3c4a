// Exact projection onto the free region: goal inside, KKT conditions, optimality against a
// brute-force grid, empty regions.
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "quadmpc/obstacles/convexify.hpp"
#include "quadmpc/obstacles/projection.hpp"

namespace quadmpc::obstacles {
namespace {

Halfplane make_halfplane(double nx, double ny, double offset, int obstacle = 0) {
  Halfplane h;
  h.normal = Eigen::Vector2d(nx, ny).normalized();
  h.offset = offset;
  h.obstacle = obstacle;
  return h;
}

// KKT of min 1/2|q - g|^2 s.t. n_i'q >= b_i: q - g = sum_i lambda_i n_i over the active set,
// lambda_i >= 0. Returns the residual of the best nonnegative fit (brute force over subsets of
// at most two active normals, enough in 2-D by Caratheodory).
double kkt_residual(const FreeRegion& region, const ProjectionResult& res,
                    const Eigen::Vector2d& goal) {
  const Eigen::Vector2d r = res.point - goal;
  if (r.norm() == 0.0) return 0.0;
  double best = r.norm();
  for (int a = 0; a < res.num_active; ++a) {
    const Eigen::Vector2d& na = region[res.active[a]].normal;
    const double lam = na.dot(r);
    if (lam >= 0.0) best = std::min(best, (r - lam * na).norm());
    for (int b = a + 1; b < res.num_active; ++b) {
      const Eigen::Vector2d& nb = region[res.active[b]].normal;
      Eigen::Matrix2d N;
      N << na, nb;
      if (std::abs(N.determinant()) < 1e-12) continue;
      const Eigen::Vector2d l = N.lu().solve(r);
      if (l.minCoeff() >= -1e-9) best = std::min(best, (r - N * l).norm());
    }
  }
  return best;
}

TEST(Projection, GoalInsideReturnsItself) {
  FreeRegion region;
  region.push_back(make_halfplane(1, 0, 0.0));
  region.push_back(make_halfplane(0, 1, -1.0));
  const Eigen::Vector2d goal(3.0, 2.0);
  const ProjectionResult res = project(region, goal);
  EXPECT_EQ(res.status, ProjectionStatus::kInside);
  EXPECT_EQ(res.point, goal);
  EXPECT_EQ(res.num_active, 0);
  EXPECT_EQ(res.distance, 0.0);
  // No halfplanes at all: the whole plane.
  const ProjectionResult whole = project(FreeRegion{}, goal);
  EXPECT_EQ(whole.status, ProjectionStatus::kInside);
  EXPECT_EQ(whole.point, goal);
}

TEST(Projection, EdgeAndVertexCases) {
  FreeRegion region;  // x >= 1, y >= 2
  region.push_back(make_halfplane(1, 0, 1.0));
  region.push_back(make_halfplane(0, 1, 2.0));
  ProjectionResult res = project(region, Eigen::Vector2d(0.0, 5.0));  // edge x = 1
  EXPECT_EQ(res.status, ProjectionStatus::kProjected);
  EXPECT_NEAR((res.point - Eigen::Vector2d(1.0, 5.0)).norm(), 0.0, 1e-15);
  ASSERT_EQ(res.num_active, 1);
  EXPECT_EQ(res.active[0], 0);
  res = project(region, Eigen::Vector2d(-3.0, -4.0));  // vertex
  EXPECT_NEAR((res.point - Eigen::Vector2d(1.0, 2.0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(res.num_active, 2);
  EXPECT_NEAR(res.distance, std::hypot(4.0, 6.0), 1e-14);
}

TEST(Projection, MatchesBruteForceGridAndKkt) {
  Random rng(5);
  int projected = 0;
  for (int trial = 0; trial < 150; ++trial) {
    std::vector<Cylinder> obs;
    const int count = 2 + static_cast<int>(rng.uniform() * 6);
    for (int i = 0; i < count; ++i) {
      obs.push_back({rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(0.2, 1.0)});
    }
    const Eigen::Vector2d p(rng.uniform(-8, 8), rng.uniform(-8, 8));
    if (clearance(obs, 0.4, p) <= 0.0) continue;
    std::vector<double> tilts;
    draw_tilts(rng, 0.1, count, tilts);
    FreeRegion region;
    convexify(obs, 0.4, p, tilts, region);
    const Eigen::Vector2d goal(rng.uniform(-10, 10), rng.uniform(-10, 10));
    const ProjectionResult res = project(region, goal);
    if (res.status == ProjectionStatus::kEmpty) continue;  // possible after tilting
    EXPECT_LE(res.max_violation, kProjectionTolerance);
    EXPECT_LE(kkt_residual(region, res, goal), 1e-9) << "trial " << trial;
    if (res.status == ProjectionStatus::kInside) {
      EXPECT_EQ(res.point, goal);
      continue;
    }
    ++projected;
    // Grid search: nothing feasible on a fine grid around the answer is closer than it. The
    // second check only keeps the oracle from being vacuous (in a thin wedge the nearest
    // feasible grid point can be several h away).
    const double h = 0.005;
    double best_grid = std::numeric_limits<double>::infinity();
    for (int ix = -200; ix <= 200; ++ix) {
      for (int iy = -200; iy <= 200; ++iy) {
        const Eigen::Vector2d q = res.point + h * Eigen::Vector2d(ix, iy);
        if (contains(region, q)) best_grid = std::min(best_grid, (q - goal).norm());
      }
    }
    EXPECT_LE(res.distance, best_grid + 1e-12) << "trial " << trial;
    EXPECT_LE(best_grid - res.distance, 10.0 * h) << "trial " << trial;
  }
  EXPECT_GT(projected, 30);
}

TEST(Projection, DegenerateRegionSinglePoint) {
  FreeRegion region;  // x >= 1, x <= 1, y >= 0, y <= 0 -> the point (1, 0)
  region.push_back(make_halfplane(1, 0, 1.0));
  region.push_back(make_halfplane(-1, 0, -1.0));
  region.push_back(make_halfplane(0, 1, 0.0));
  region.push_back(make_halfplane(0, -1, 0.0));
  const ProjectionResult res = project(region, Eigen::Vector2d(4.0, 3.0));
  EXPECT_EQ(res.status, ProjectionStatus::kProjected);
  EXPECT_NEAR((res.point - Eigen::Vector2d(1.0, 0.0)).norm(), 0.0, 1e-12);
}

TEST(Projection, EmptyStripReportsLeastViolatingPoint) {
  FreeRegion region;  // x >= 2 and x <= 0: empty; least max violation 1 on the line x = 1
  region.push_back(make_halfplane(1, 0, 2.0));
  region.push_back(make_halfplane(-1, 0, 0.0));
  const ProjectionResult res = project(region, Eigen::Vector2d(5.0, 3.0));
  EXPECT_EQ(res.status, ProjectionStatus::kEmpty);
  EXPECT_NEAR(res.point.x(), 1.0, 1e-8);
  EXPECT_NEAR(res.point.y(), 3.0, 1e-8);  // the minimiser closest to the goal
  EXPECT_NEAR(res.max_violation, 1.0, 1e-8);
  EXPECT_EQ(res.num_active, 2);
}

TEST(Projection, EmptyTriangleReportsChebyshevLikePoint) {
  // Three halfplanes whose normals point outward from the origin: n_k'q >= 1 for normals at
  // 0, 120, 240 degrees: empty. By symmetry the least max violation is 1 at the origin.
  FreeRegion region;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * 3.14159265358979323846 * k / 3.0;
    region.push_back(make_halfplane(std::cos(a), std::sin(a), 1.0, k));
  }
  const ProjectionResult res = project(region, Eigen::Vector2d(7.0, -2.0));
  EXPECT_EQ(res.status, ProjectionStatus::kEmpty);
  EXPECT_NEAR(res.point.norm(), 0.0, 1e-8);
  EXPECT_NEAR(res.max_violation, 1.0, 1e-8);
  // Random points never do better.
  Random rng(9);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d q(rng.uniform(-3, 3), rng.uniform(-3, 3));
    EXPECT_GE(max_violation(region, q), res.max_violation - 1e-9);
  }
}

TEST(Projection, EmptyRegionFromObstaclesDetected) {
  // Drone (in collision) exactly between two obstacles whose inflated disks overlap: the
  // tangent lines are parallel and face each other, x >= 0.2 and x <= -0.2: no room.
  const std::vector<Cylinder> obs{{-1.0, 0.0, 1.0}, {1.0, 0.0, 1.0}};
  FreeRegion region;
  convexify(obs, 0.2, Eigen::Vector2d(0.0, 0.0), {}, region);
  const ProjectionResult res = project(region, Eigen::Vector2d(0.0, 10.0));
  EXPECT_EQ(res.status, ProjectionStatus::kEmpty);
  EXPECT_NEAR(res.max_violation, 0.2, 1e-8);
  EXPECT_NEAR((res.point - Eigen::Vector2d(0.0, 10.0)).norm(), 0.0, 1e-8);
  EXPECT_TRUE(std::isfinite(res.point.x()) && std::isfinite(res.point.y()));
  EXPECT_FALSE(contains(region, res.point));
}

TEST(Projection, ContainsHonoursMargin) {
  FreeRegion region;
  region.push_back(make_halfplane(1, 0, 1.0));
  EXPECT_TRUE(contains(region, Eigen::Vector2d(1.5, 0.0)));
  EXPECT_TRUE(contains(region, Eigen::Vector2d(1.5, 0.0), 0.5));
  EXPECT_FALSE(contains(region, Eigen::Vector2d(1.5, 0.0), 0.6));
  EXPECT_FALSE(contains(region, Eigen::Vector2d(0.9, 0.0)));
  EXPECT_DOUBLE_EQ(max_violation(region, Eigen::Vector2d(0.5, 0.0)), 0.5);
  EXPECT_DOUBLE_EQ(max_violation(region, Eigen::Vector2d(2.0, 0.0)), 0.0);
}

}  // namespace
}  // namespace quadmpc::obstacles
