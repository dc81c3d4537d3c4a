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

std::string profile_text(const ProfileReport& r);
nlohmann::json profile_json(const ProfileReport& r);

}  // namespace quadmpc::app
