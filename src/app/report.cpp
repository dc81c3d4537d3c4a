#include "quadmpc/app/report.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/csv.hpp"
#include "app/sweep_files.hpp"
#include "quadmpc/common/error.hpp"
#include "quadmpc/common/statistics.hpp"
#include "quadmpc/io/files.hpp"

namespace fs = std::filesystem;

namespace quadmpc::app {

namespace {

constexpr const char* kReportFormat = "quadmpc report 1";

std::optional<double> number(const std::string& cell) {
  if (cell.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// The p-quantile of the samples, null when there are none.
nlohmann::json quantile(const std::vector<double>& v, double p) {
  return v.empty() ? nlohmann::json(nullptr) : nlohmann::json(percentile(v, p));
}

/// The figures of a group of rows (a variant, or every run).
struct Group {
  int runs = 0, ok = 0, reached = 0, collision_runs = 0, collisions = 0;
  int solver_failures = 0, solver_failure_runs = 0, fallbacks = 0, fallback_runs = 0;
  std::vector<double> clearance, time_to_goal, tracking_cost, solve_p50, solve_p95, solve_max;
  int notable_runs = 0;               ///< runs that failed, collided or missed the goal
  std::vector<std::string> notable;  ///< the first kNotableKept of them (text)

  nlohmann::json json() const {
    auto stats = [](const std::vector<double>& v, std::initializer_list<std::pair<const char*, double>> qs) {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& [name, p] : qs) j[name] = quantile(v, p);
      return j;
    };
    nlohmann::json j;
    j["runs"] = runs;
    j["ok"] = ok;
    j["errors"] = runs - ok;
    j["reached_goal"] = reached;
    j["goal_rate"] = runs ? static_cast<double>(reached) / runs : 0.0;
    j["collision_runs"] = collision_runs;
    j["collisions"] = collisions;
    j["solver_failures"] = solver_failures;
    j["solver_failure_runs"] = solver_failure_runs;
    j["fallbacks"] = fallbacks;
    j["fallback_runs"] = fallback_runs;
    j["min_clearance_m"] = stats(clearance, {{"min", 0.0}, {"p5", 0.05}, {"median", 0.5}, {"max", 1.0}});
    j["min_clearance_m"]["runs"] = clearance.size();
    j["time_to_goal_s"] = stats(time_to_goal, {{"min", 0.0}, {"median", 0.5}, {"p95", 0.95}, {"max", 1.0}});
    j["time_to_goal_s"]["runs"] = time_to_goal.size();
    j["tracking_cost_m2s"] = stats(tracking_cost, {{"median", 0.5}, {"p95", 0.95}, {"max", 1.0}});
    j["tracking_cost_m2s"]["runs"] = tracking_cost.size();
    j["solve_time_ms"] = {{"median_of_p50", quantile(solve_p50, 0.5)},
                          {"p95_of_p95", quantile(solve_p95, 0.95)},
                          {"max", quantile(solve_max, 1.0)}};
    j["samples"] = {{"min_clearance_m", clearance}, {"time_to_goal_s", time_to_goal}};
    j["notable_runs"] = notable_runs;
    j["notable"] = notable;
    return j;
  }
};

constexpr std::size_t kNotableKept = 20;  // per variant, in the page

std::string fixed(const nlohmann::json& v, int digits) {
  if (v.is_null()) return "-";
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << v.get<double>();
  return o.str();
}

std::string markdown_cell(std::string s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += "\\|";
    else out += c;
  }
  return out;
}

}  // namespace

nlohmann::json sweep_report(const fs::path& sweep_dir) {
  const fs::path json_path = sweep_dir / "sweep.json", csv_path = sweep_dir / "sweep.csv";
  if (!fs::is_directory(sweep_dir))
    throw InputError(sweep_dir.string(), 0, 0, "", "no such folder (expected a folder written by quadmpc sweep or merge)");
  if (!fs::exists(json_path) || !fs::exists(csv_path))
    throw InputError(sweep_dir.string(), 0, 0, "",
                     "not a finished sweep folder (expected sweep.json and sweep.csv, written by quadmpc sweep or merge)");
  const nlohmann::json description = read_json(json_path);
  std::vector<std::string> axis_keys;
  nlohmann::json axes = nlohmann::json::array();
  if (!description.contains("axes") || !description["axes"].is_array())
    throw InputError(json_path.string(), 0, 0, "axes", "expected the list of swept keys of quadmpc sweep");
  for (const auto& a : description["axes"]) {
    if (!a.contains("key") || !a["key"].is_string() || !a.contains("values") || !a["values"].is_array())
      throw InputError(json_path.string(), 0, 0, "axes", "expected {key, values} for each swept key");
    bool numeric = true;
    for (const auto& v : a["values"]) numeric = numeric && v.is_string() && number(v.get<std::string>()).has_value();
    axis_keys.push_back(a["key"].get<std::string>());
    axes.push_back({{"key", a["key"]}, {"values", a["values"]}, {"numeric", numeric}});
  }

  const auto lines = csv::lines(io::read_file(csv_path));
  if (lines.empty()) throw InputError(csv_path.string(), 1, 1, "", "empty file (expected the header of sweep.csv)");
  const auto header = csv::split_line(lines[0]);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const std::string& need : std::vector<std::string>{"run_id", "index", "seed", "status", "error", "reached_goal",
                                                          "time_to_goal", "min_clearance", "collisions", "solver_failures",
                                                          "fallbacks", "solve_time_p50_ms", "solve_time_p95_ms",
                                                          "solve_time_max_ms"})
    if (!col.count(need)) throw InputError(csv_path.string(), 1, 1, "", "no column " + need + " (expected the header of sweep.csv)");
  for (const auto& k : axis_keys)
    if (!col.count(k)) throw InputError(csv_path.string(), 1, 1, "", "no column " + k + " (a swept key of sweep.json)");

  // Variants in the order of the product (first axis slowest), as sweep.json lists the values.
  std::map<std::vector<std::string>, std::size_t> variant_of;
  std::vector<std::vector<std::string>> variant_values;
  {
    std::vector<std::size_t> digit(axes.size(), 0);
    std::size_t total = 1;
    for (const auto& a : axes) total *= std::max<std::size_t>(1, a["values"].size());
    for (std::size_t v = 0; v < total; ++v) {
      std::size_t rest = v;
      std::vector<std::string> values(axes.size());
      for (int a = static_cast<int>(axes.size()) - 1; a >= 0; --a) {
        const std::size_t n = std::max<std::size_t>(1, axes[a]["values"].size());
        values[a] = axes[a]["values"][rest % n].get<std::string>();
        rest /= n;
      }
      variant_of.emplace(values, variant_values.size());
      variant_values.push_back(values);
    }
  }
  std::vector<Group> groups(variant_values.size());
  Group all;
  for (std::size_t li = 1; li < lines.size(); ++li) {
    if (lines[li].empty()) continue;
    const auto cells = csv::split_line(lines[li]);
    const int line = static_cast<int>(li + 1);
    if (cells.size() != header.size())
      throw InputError(csv_path.string(), line, 1, "", "expected " + std::to_string(header.size()) + " cells, got " +
                                                           std::to_string(cells.size()));
    std::vector<std::string> values;
    for (const auto& k : axis_keys) values.push_back(cells[col[k]]);
    const auto it = variant_of.find(values);
    if (it == variant_of.end())
      throw InputError(csv_path.string(), line, 1, "", "axis values not in sweep.json (expected a row of this sweep)");
    for (Group* g : {&groups[it->second], &all}) {
      Group& G = *g;
      ++G.runs;
      const std::string& id = cells[col["run_id"]];
      const std::string seed = cells[col["seed"]];
      if (cells[col["status"]] != "ok") {
        ++G.notable_runs;
        if (G.notable.size() < kNotableKept) G.notable.push_back("run " + id + " (seed " + seed + "): error: " + cells[col["error"]]);
        continue;
      }
      ++G.ok;
      const bool reached = cells[col["reached_goal"]] == "true";
      G.reached += reached;
      const int collisions = static_cast<int>(number(cells[col["collisions"]]).value_or(0));
      G.collisions += collisions;
      G.collision_runs += collisions > 0;
      const int failures = static_cast<int>(number(cells[col["solver_failures"]]).value_or(0));
      G.solver_failures += failures;
      G.solver_failure_runs += failures > 0;
      const int fallbacks = static_cast<int>(number(cells[col["fallbacks"]]).value_or(0));
      G.fallbacks += fallbacks;
      G.fallback_runs += fallbacks > 0;
      if (const auto c = number(cells[col["min_clearance"]])) G.clearance.push_back(*c);
      if (const auto t = number(cells[col["time_to_goal"]]); t && reached) G.time_to_goal.push_back(*t);
      if (const auto it = col.find("tracking_cost"); it != col.end())  // sweeps before it was a column lack it
        if (const auto v = number(cells[it->second])) G.tracking_cost.push_back(*v);
      if (const auto v = number(cells[col["solve_time_p50_ms"]])) G.solve_p50.push_back(*v);
      if (const auto v = number(cells[col["solve_time_p95_ms"]])) G.solve_p95.push_back(*v);
      if (const auto v = number(cells[col["solve_time_max_ms"]])) G.solve_max.push_back(*v);
      if (collisions > 0 || !reached) ++G.notable_runs;
      if ((collisions > 0 || !reached) && G.notable.size() < kNotableKept)
        G.notable.push_back("run " + id + " (seed " + seed + "): " + (collisions > 0 ? std::to_string(collisions) + " collisions" : "") +
                            (collisions > 0 && !reached ? ", " : "") + (!reached ? "goal not reached" : "") +
                            ", min clearance " + (cells[col["min_clearance"]].empty() ? "-" : cells[col["min_clearance"]]) + " m");
    }
  }

  nlohmann::json report;
  report["format"] = kReportFormat;
  report["sweep"] = sweep_dir.string();
  report["scenario_name"] = description.value("scenario_name", std::string());
  report["seeds"] = description.value("seeds", nlohmann::json(nullptr));
  report["axes"] = axes;
  report["runs"] = all.runs;
  nlohmann::json variants = nlohmann::json::array();
  for (std::size_t v = 0; v < groups.size(); ++v) {
    if (groups[v].runs == 0) continue;  // a shard's sweep.csv holds some variants only
    nlohmann::json j = groups[v].json();
    std::string label;
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t a = 0; a < axis_keys.size(); ++a) {
      label += (a ? ", " : "") + axis_keys[a] + "=" + variant_values[v][a];
      values[axis_keys[a]] = variant_values[v][a];
    }
    j["label"] = label.empty() ? "all runs" : label;
    j["values"] = values;
    variants.push_back(j);
  }
  report["variants"] = variants;
  report["all"] = all.json();
  return report;
}

std::string report_markdown(const nlohmann::json& r, const std::vector<std::string>& figures,
                            const std::string& figures_missing) {
  std::ostringstream o;
  o << "# Sweep report: " << r["scenario_name"].get<std::string>() << "\n\n";
  o << "Sweep folder `" << r["sweep"].get<std::string>() << "`: " << r["runs"].get<int>() << " runs";
  if (!r["seeds"].is_null()) o << ", seeds " << r["seeds"]["first"] << ".." << r["seeds"]["last"];
  if (!r["axes"].empty()) {
    o << "; swept keys: ";
    bool first = true;
    for (const auto& a : r["axes"]) {
      o << (first ? "" : ", ") << "`" << a["key"].get<std::string>() << "` (";
      first = false;
      for (std::size_t i = 0; i < a["values"].size(); ++i) o << (i ? ", " : "") << a["values"][i].get<std::string>();
      o << ")";
    }
  }
  o << ".\n\n";
  o << "| variant | runs | errors | goal reached | collisions (runs) | solver failures (runs) | fallbacks (runs) | "
       "min clearance [m] min / p5 / median | time to goal [s] median / p95 / max | tracking cost [m^2 s] median / p95 | "
       "solve time [ms] p50 / p95 / max |\n";
  o << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto row = [&](const std::string& label, const nlohmann::json& g) {
    const auto& c = g["min_clearance_m"];
    const auto& t = g["time_to_goal_s"];
    const auto& s = g["solve_time_ms"];
    const auto& j = g["tracking_cost_m2s"];
    o << "| " << markdown_cell(label) << " | " << g["runs"] << " | " << g["errors"] << " | " << g["reached_goal"] << " ("
      << fixed(100.0 * g["goal_rate"].get<double>(), 1) << " %) | " << g["collisions"] << " (" << g["collision_runs"]
      << ") | " << g["solver_failures"] << " (" << g["solver_failure_runs"] << ") | " << g["fallbacks"] << " ("
      << g["fallback_runs"] << ") | " << fixed(c["min"], 3) << " / " << fixed(c["p5"], 3) << " / " << fixed(c["median"], 3)
      << " | " << fixed(t["median"], 2) << " / " << fixed(t["p95"], 2) << " / " << fixed(t["max"], 2) << " | "
      << fixed(j["median"], 2) << " / " << fixed(j["p95"], 2) << " | " << fixed(s["median_of_p50"], 3) << " / " << fixed(s["p95_of_p95"], 3) << " / " << fixed(s["max"], 3) << " |\n";
  };
  for (const auto& v : r["variants"]) row(v["label"].get<std::string>(), v);
  if (r["variants"].size() > 1) row("**all runs**", r["all"]);
  o << "\nGoal reached counts the runs whose distance to the goal fell below `goal.tolerance`; a run that ended in an "
       "error counts as not reached. Min clearance is each run's smallest distance from the vehicle to an obstacle "
       "surface inflated by the vehicle radius (negative: a collision), over the runs with obstacles; time to goal is "
       "over the runs that reached it; tracking cost is each run's integral of the squared distance to the goal, over "
       "the runs that finished; solve time is the median over the runs of each run's median solve, the 95th "
       "percentile of the runs' 95th percentiles, and the largest solve (wall clock).\n";

  o << "\n## Figures\n\n";
  if (!figures_missing.empty()) o << "Not drawn: " << figures_missing << ".\n";
  for (const auto& f : figures) o << "![" << fs::path(f).stem().string() << "](" << f << ")\n\n";

  bool any = false;
  for (const auto& v : r["variants"]) any = any || !v["notable"].empty();
  if (any) {
    o << "## Runs that failed, collided or missed the goal\n\n";
    for (const auto& v : r["variants"]) {
      if (v["notable"].empty()) continue;
      o << "- " << markdown_cell(v["label"].get<std::string>()) << ":\n";
      for (const auto& n : v["notable"]) o << "  - " << markdown_cell(n.get<std::string>()) << "\n";
      const int listed = static_cast<int>(v["notable"].size()), total = v["notable_runs"].get<int>();
      if (total > listed) o << "  - (the first " << listed << " of " << total << " listed)\n";
    }
  }
  return o.str();
}

std::optional<fs::path> find_report_script() {
  std::vector<fs::path> candidates;
  if (const char* dir = std::getenv("QUADMPC_SCRIPTS"); dir && *dir) candidates.push_back(fs::path(dir) / "report_figures");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "scripts" / "report_figures");
#ifdef QUADMPC_SOURCE_TREE
  candidates.push_back(fs::path(QUADMPC_SOURCE_TREE) / "scripts" / "report_figures");
#endif
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return c;
  return std::nullopt;
}

ReportResult write_report(const fs::path& sweep_dir, const ReportOptions& options) {
  const nlohmann::json report = sweep_report(sweep_dir);
  ReportResult result;
  const fs::path out = options.out.empty() ? sweep_dir / "report" : options.out;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw InputError("--out", 0, 0, "", "cannot create the output folder " + out.string() + (ec ? " (" + ec.message() + ")" : ""));
  result.json = out / "report.json";
  io::write_file_atomic(result.json, report.dump(1) + "\n");
  result.runs = report["runs"].get<int>();
  result.variants = static_cast<int>(report["variants"].size());

  std::vector<std::string> figure_names{"min_clearance.png", "time_to_goal.png"};
  for (const auto& a : report["axes"])
    if (a["numeric"].get<bool>()) figure_names.push_back("goal_rate_" + figure_key(a["key"].get<std::string>()) + ".png");
  if (!options.figures) {
    result.figures_missing = "--no-figures";
  } else {
    const std::optional<fs::path> script = options.script.empty() ? find_report_script() : std::optional(options.script);
    if (!script) {
      result.figures_missing = "scripts/report_figures not found (set QUADMPC_SCRIPTS to the scripts folder of a clone)";
    } else {
      for (const auto& f : figure_names) fs::remove(out / f, ec);
      const fs::path err = out / ".report_figures.stderr";
      const std::string python = "/usr/bin/python3", script_text = script->string(), json_text = result.json.string(),
                        out_text = out.string(), err_text = err.string();
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
      if (pid == 0) {
        const int null = ::open("/dev/null", O_RDWR), e = ::open(err_text.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (null < 0 || e < 0) ::_exit(127);
        ::dup2(null, 0);
        ::dup2(null, 1);
        ::dup2(e, 2);
        ::execl(python.c_str(), python.c_str(), script_text.c_str(), json_text.c_str(), "--out", out_text.c_str(),
                static_cast<char*>(nullptr));
        ::_exit(127);
      }
      int status = 0;
      ::waitpid(pid, &status, 0);
      std::string err_out;
      try { err_out = io::read_file(err); } catch (const std::runtime_error&) {}
      fs::remove(err, ec);
      const auto nl = err_out.find('\n');
      if (nl != std::string::npos) err_out.resize(nl);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        result.figures_missing = WIFEXITED(status) && WEXITSTATUS(status) == 127 && err_out.empty()
                                     ? "cannot run " + python + " " + script_text
                                     : script_text + " failed" + (err_out.empty() ? std::string() : ": " + err_out);
      }
    }
  }
  std::vector<std::string> drawn;
  if (result.figures_missing.empty())
    for (const auto& f : figure_names) {
      if (fs::exists(out / f)) {
        drawn.push_back(f);
        result.figures.push_back(out / f);
      } else if (result.figures_missing.empty()) {
        result.figures_missing = "the figure script wrote no " + f;
      }
    }
  result.markdown = out / "report.md";
  io::write_file_atomic(result.markdown, report_markdown(report, drawn, result.figures_missing));
  return result;
}

std::string figure_key(const std::string& key) {
  std::string s;
  for (const char c : key) s += (std::isalnum(static_cast<unsigned char>(c)) ? c : '_');
  return s;
}

}  // namespace quadmpc::app
