// The run folder of a flight among moving cylinders, checked from its files alone (issue
// "Moving obstacles"): obstacles.csv against the analytic motion of the resolved scenario, the
// logged clearance recomputed from obstacles.csv and log.csv, and halfplanes.csv (the QP's first
// stage) excluding each cylinder at that stage's time.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "batch_test_util.hpp"
#include "quadmpc/scenario/loader.hpp"

using namespace batch_test;

namespace {

double cell(const std::vector<std::string>& row, int column_index) {
  EXPECT_GE(column_index, 0);
  return std::stod(row.at(static_cast<std::size_t>(column_index)));
}

TEST(MovingLogs, ClearanceFromTheObstacleTracksEqualsTheLoggedOne) {
  const fs::path out = fresh_dir("moving_logs");
  const Result run = cli("run " + source_path("scenarios/moving_head_on.yaml") + " --set duration=12 --out " +
                         out.string() + " --quiet");
  ASSERT_EQ(run.status, 0) << run.err;
  const quadmpc::Scenario s = quadmpc::load_scenario_file((out / "scenario.resolved.yaml").string());
  const auto log = rows(out / "log.csv");
  const auto tracks = rows(out / "obstacles.csv");
  const auto planes = rows(out / "halfplanes.csv");
  ASSERT_EQ(tracks.front(), (std::vector<std::string>{"t", "id", "x", "y", "radius"}));
  ASSERT_EQ(planes.front(), (std::vector<std::string>{"t", "id", "normal_x", "normal_y", "offset"}));
  const std::size_t m = s.obstacles.size();
  ASSERT_EQ(tracks.size(), 1 + (log.size() - 1) * m);
  const int ct = column(log.front(), "t"), cx = column(log.front(), "x"), cy = column(log.front(), "y");
  const int cc = column(log.front(), "clearance"), ch = column(log.front(), "halfplanes");
  std::map<std::string, std::vector<std::vector<std::string>>> planes_at;  // by t as written
  for (std::size_t i = 1; i < planes.size(); ++i) planes_at[planes[i][0]].push_back(planes[i]);
  double closest = INFINITY;
  for (std::size_t k = 1; k < log.size(); ++k) {
    const double t = cell(log[k], ct);
    const double x = cell(log[k], cx), y = cell(log[k], cy);
    double clearance = INFINITY;
    for (std::size_t i = 0; i < m; ++i) {
      const auto& row = tracks[1 + (k - 1) * m + i];
      ASSERT_EQ(row[0], log[k][static_cast<std::size_t>(ct)]);
      ASSERT_EQ(std::stoul(row[1]), i);
      const quadmpc::Cylinder& c = s.obstacles[i];
      EXPECT_NEAR(cell(row, 2), c.cx + c.vx * t, 1e-12);  // the analytic motion
      EXPECT_NEAR(cell(row, 3), c.cy + c.vy * t, 1e-12);
      EXPECT_EQ(cell(row, 4), c.radius);
      clearance = std::min(clearance, std::hypot(x - cell(row, 2), y - cell(row, 3)) - cell(row, 4) - s.vehicle.radius);
    }
    EXPECT_NEAR(cell(log[k], cc), clearance, 1e-12) << "t = " << t;
    closest = std::min(closest, clearance);
    // The first stage's halfplanes: as many as the log says, each keeping out its cylinder at t + dt.
    const auto& here = planes_at[log[k][static_cast<std::size_t>(ct)]];
    ASSERT_EQ(static_cast<int>(here.size()), static_cast<int>(cell(log[k], ch))) << "t = " << t;
    for (const auto& h : here) {
      const quadmpc::Cylinder c = s.obstacles.at(std::stoul(h[1])).at(t + s.controller.dt);
      const double inflated = c.radius + s.vehicle.radius + s.controller.obstacle_margin;
      const double nx = cell(h, 2), ny = cell(h, 3), offset = cell(h, 4);
      EXPECT_NEAR(std::hypot(nx, ny), 1.0, 1e-12);
      EXPECT_NEAR(offset - (nx * c.cx + ny * c.cy), inflated, 1e-9) << "t = " << t;  // tangent to that disk
    }
  }
  EXPECT_LT(closest, 1.0);  // the cylinder did come close: the check saw the encounter
}

TEST(MovingLogs, StandingObstaclesWriteNoTracks) {
  const fs::path out = fresh_dir("standing_logs");
  const Result run = cli("run " + source_path("scenarios/paper.yaml") + " --set duration=1 --out " + out.string() +
                         " --quiet");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_FALSE(fs::exists(out / "obstacles.csv"));
  EXPECT_TRUE(fs::exists(out / "halfplanes.csv"));
  const Result none = cli("run " + source_path("scenarios/moving_head_on.yaml") + " --set duration=1 --logs none --out " +
                          (out / "none").string() + " --quiet");
  ASSERT_EQ(none.status, 0) << none.err;
  EXPECT_FALSE(fs::exists(out / "none" / "obstacles.csv"));
  EXPECT_FALSE(fs::exists(out / "none" / "halfplanes.csv"));
}

}  // namespace
