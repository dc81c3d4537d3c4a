#include "quadmpc/app/profile.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "quadmpc/common/statistics.hpp"
#include "quadmpc/sim/closed_loop.hpp"
#include "quadmpc/sim/controller_design.hpp"

namespace quadmpc::app {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

/// One flight's parts [s], in the printed order.
std::vector<std::pair<std::string, double>> one_flight(const Scenario& s, int& steps) {
  const auto t0 = Clock::now();
  sim::RunResult r;
  double design = 0.0;
  sim::visit_model(s.controller.model, [&](auto nx) {
    const auto d = sim::design_controller<nx()>(s);
    design = seconds_since(t0);
    r = sim::run_closed_loop(s, d);
  });
  const auto t1 = Clock::now();
  const std::string csv = sim::log_csv(r);
  const std::string json = sim::summary_json(r.summary).dump(2);
  const double logs = seconds_since(t1);
  steps = r.summary.steps;
  volatile std::size_t sink = csv.size() + json.size();  // keeps the text alive
  (void)sink;
  const sim::LoopProfile& p = r.profile;
  return {{"controller design", design}, {"loop set-up", p.setup}, {"wind", p.wind},
          {"observer", p.observer},       {"planner", p.planner},   {"target selector", p.target},
          {"QP solver", p.solver},         {"controller (around the solves)", p.controller},
          {"plant", p.plant},             {"log rows", p.logging},  {"summary", p.summary},
          {"log.csv and summary.json text", logs}};
}


using Flight = std::vector<std::pair<std::string, double>>;

/// The report of flights of one scenario: per part the median over the flights.
ProfileReport medians(const Scenario& s, int steps, const std::vector<Flight>& flights) {
  ProfileReport report;
  report.scenario = s.name;
  report.runs = static_cast<int>(flights.size());
  report.steps = steps;
  std::vector<double> totals;
  for (const auto& f : flights) {
    double t = 0.0;
    for (const auto& [name, v] : f) t += v;
    totals.push_back(t);
  }
  for (std::size_t j = 0; j < flights.front().size(); ++j) {
    std::vector<double> v;
    for (const auto& f : flights) v.push_back(f[j].second);
    report.parts.emplace_back(flights.front()[j].first, percentile(v, 0.5));
  }
  report.flight_s = percentile(totals, 0.5);
  return report;
}

/// Median per step [us] of a part, or of the sum of several.
double per_step_us(const ProfileReport& r, std::initializer_list<const char*> parts) {
  double v = 0.0;
  for (const auto& [name, seconds] : r.parts)
    for (const char* p : parts)
      if (name == p) v += seconds;
  return r.steps > 0 ? 1e6 * v / r.steps : 0.0;
}

struct Comparison {
  const char* label;
  std::initializer_list<const char*> parts;
};
const Comparison kComparisons[] = {
    {"planner", {"planner"}},
    {"QP solver", {"QP solver"}},
    {"controller (around the solves)", {"controller (around the solves)"}},
    {"planner + controller + QP solver", {"planner", "controller (around the solves)", "QP solver"}},
};

}  // namespace

ProfileReport profile_scenario(const Scenario& s, const ProfileOptions& options) {
  int steps = 0;
  (void)one_flight(s, steps);  // warm-up: first-touch memory and caches are not counted
  std::vector<Flight> flights;
  for (int i = 0; i < options.runs; ++i) flights.push_back(one_flight(s, steps));
  return medians(s, steps, flights);
}

TwinProfile profile_standing_twin(const Scenario& s, const ProfileOptions& options) {
  Scenario standing = s;
  standing.name = s.name + " (standing)";
  for (Cylinder& c : standing.obstacles) c.vx = c.vy = 0.0;
  int steps_m = 0, steps_s = 0;
  (void)one_flight(s, steps_m);
  (void)one_flight(standing, steps_s);
  std::vector<Flight> moving_flights, standing_flights;
  for (int i = 0; i < options.runs; ++i) {  // in turn, so both meet the same machine
    moving_flights.push_back(one_flight(s, steps_m));
    standing_flights.push_back(one_flight(standing, steps_s));
  }
  return {medians(s, steps_m, moving_flights), medians(standing, steps_s, standing_flights)};
}

std::string profile_text(const TwinProfile& r) {
  std::string out = profile_text(r.moving) + profile_text(r.standing);
  out += "  per step us                          moving    standing   moving / standing\n";
  char buf[160];
  for (const Comparison& c : kComparisons) {
    const double m = per_step_us(r.moving, c.parts), st = per_step_us(r.standing, c.parts);
    std::snprintf(buf, sizeof buf, "  %-34s %8.2f %11.2f %12.2f\n", c.label, m, st, st > 0.0 ? m / st : 0.0);
    out += buf;
  }
  return out;
}

nlohmann::json profile_json(const TwinProfile& r) {
  nlohmann::json j{{"moving", profile_json(r.moving)}, {"standing", profile_json(r.standing)}};
  j["per_step_us"] = nlohmann::json::array();
  for (const Comparison& c : kComparisons) {
    const double m = per_step_us(r.moving, c.parts), st = per_step_us(r.standing, c.parts);
    j["per_step_us"].push_back({{"part", c.label}, {"moving", m}, {"standing", st}, {"ratio", sim::number_or_null(st > 0.0 ? m / st : NAN)}});
  }
  return j;
}


std::string profile_text(const ProfileReport& r) {
  std::string out = "quadmpc profile: " + r.scenario + ", " + std::to_string(r.steps) + " steps per flight (medians of " +
                    std::to_string(r.runs) + " flights after a warm-up flight)\n";
  out += "  part                                 total ms   per step us   share\n";
  double sum = 0.0;
  for (const auto& [name, v] : r.parts) sum += v;
  char buf[160];
  for (const auto& [name, v] : r.parts) {
    std::snprintf(buf, sizeof buf, "  %-34s %10.3f %13.2f %6.1f %%\n", name.c_str(), 1e3 * v,
                  r.steps > 0 ? 1e6 * v / r.steps : 0.0, sum > 0.0 ? 100.0 * v / sum : 0.0);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "  %-34s %10.3f %13.2f\n", "flight (median of the sums)", 1e3 * r.flight_s,
                r.steps > 0 ? 1e6 * r.flight_s / r.steps : 0.0);
  out += buf;
  return out;
}

nlohmann::json profile_json(const ProfileReport& r) {
  nlohmann::json j{{"scenario", r.scenario}, {"runs", r.runs}, {"steps", r.steps}, {"flight_s", r.flight_s}};
  j["parts_s"] = nlohmann::json::array();
  for (const auto& [name, v] : r.parts) j["parts_s"].push_back({{"part", name}, {"seconds", v}});
  return j;
}

}  // namespace quadmpc::app
