#pragma once
// `quadmpc profile`: where one flight's time goes, by part (issue "Monte Carlo at scale", item 6):
// the controller design, the closed loop's parts (sim::LoopProfile) and writing the logs. A
// benchmark that prints figures, never a pass/fail test. Nothing here prints.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "quadmpc/scenario/scenario.hpp"

namespace quadmpc::app {

struct ProfileOptions {
  int runs = 10;  ///< timed flights after one warm-up flight (median kept per part)
  /// Also profile the scenario's standing twin (every obstacle's velocity 0), the two flown in
  /// turn: what per-stage halfplanes of moving obstacles cost against one shared region.
  bool standing_twin = false;
};

struct ProfileReport {
  std::string scenario;
  int runs = 0;
  int steps = 0;  ///< control steps of one flight
  /// (part, median over the runs [s]), in the order printed: design, the loop's parts, logs.
  std::vector<std::pair<std::string, double>> parts;
  double flight_s = 0.0;  ///< median of design + loop + logs [s]
};

/// Flies s once to warm up, then options.runs times, each with its own controller design.
ProfileReport profile_scenario(const Scenario& s, const ProfileOptions& options);

/// The scenario and its standing twin, each warmed up, then flown in turn options.runs times.
struct TwinProfile {
  ProfileReport moving, standing;
};
TwinProfile profile_standing_twin(const Scenario& s, const ProfileOptions& options);

std::string profile_text(const ProfileReport& r);
nlohmann::json profile_json(const ProfileReport& r);
/// Both tables and the per-step ratios moving / standing of the planner, the QP solver, the
/// controller and the three together.
std::string profile_text(const TwinProfile& r);
nlohmann::json profile_json(const TwinProfile& r);

}  // namespace quadmpc::app
