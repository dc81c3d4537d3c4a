#include "quadmpc/app/compare.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "app/csv.hpp"
#include "quadmpc/common/error.hpp"
#include "quadmpc/io/files.hpp"
#include "quadmpc/sim/closed_loop.hpp"

namespace fs = std::filesystem;

namespace quadmpc::app {

namespace {

std::optional<double> parse_number(const std::string& s) {
  double v = 0.0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') return std::nullopt;
  const auto r = std::from_chars(b, e, v);
  if (s.empty() || r.ec != std::errc() || r.ptr != e) return std::nullopt;
  return v;
}

struct Table {
  fs::path path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

Table read_table(const fs::path& path) {
  Table t;
  t.path = path;
  if (!fs::is_regular_file(path)) throw InputError(path.string(), 0, 0, "", "missing file (expected a log.csv)");
  std::string text;
  try {
    text = io::read_file(path);
  } catch (const std::runtime_error&) {
    throw InputError(path.string(), 0, 0, "", "cannot read file");
  }
  const auto lines = csv::lines(text);
  if (lines.empty()) throw InputError(path.string(), 1, 1, "", "empty file (expected a header line)");
  t.header = csv::split_line(lines[0]);
  std::set<std::string> seen;
  for (const auto& c : t.header)
    if (!seen.insert(c).second) throw InputError(path.string(), 1, 0, c, "column named twice");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    auto cells = csv::split_line(lines[i]);
    if (cells.size() != t.header.size())
      throw InputError(path.string(), static_cast<int>(i) + 1, 0, "",
                       "wrong number of cells (expected " + std::to_string(t.header.size()) + ", got " +
                           std::to_string(cells.size()) + ")");
    t.rows.push_back(std::move(cells));
  }
  return t;
}

/// Whether two cells agree: equal text, or numbers within tolerance (equal doubles, NaNs and
/// infinities of one sign included).
bool cells_match(const std::string& a, const std::string& b, const Tolerance& tol, double* diff, double* allowed) {
  *diff = std::nan("");
  *allowed = 0.0;
  if (a == b) return true;
  const auto x = parse_number(a), y = parse_number(b);
  if (!x || !y) return false;
  if (*x == *y || (std::isnan(*x) && std::isnan(*y))) return true;
  *diff = std::abs(*x - *y);
  *allowed = tol.atol + tol.rtol * std::abs(*y);
  return std::isfinite(*diff) && *diff <= *allowed;
}

void flatten(const nlohmann::json& j, const std::string& prefix, std::map<std::string, nlohmann::json>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  } else {
    out[prefix] = j;
  }
}

bool is_wall_clock_summary_key(const std::string& key) {
  return key == "wall_time_s" || key == "solve_time_ms" || key.starts_with("solve_time_ms.");
}

std::string text_of(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

}  // namespace

std::pair<std::string, Tolerance> parse_column_tolerance(const std::string& text) {
  const auto eq = text.rfind('=');
  const auto colon = text.rfind(':');
  std::optional<double> r, a;
  if (eq != std::string::npos && eq > 0 && colon != std::string::npos && colon > eq) {
    r = parse_number(text.substr(eq + 1, colon - eq - 1));
    a = parse_number(text.substr(colon + 1));
  }
  if (!r || !a || !(*r >= 0) || !(*a >= 0) || !std::isfinite(*r) || !std::isfinite(*a))
    throw InputError("--tol", 0, 0, "", "expected column=rtol:atol with finite numbers >= 0, got '" + text + "'");
  return {text.substr(0, eq), Tolerance{*r, *a}};
}

CompareResult compare_runs(const fs::path& run, const fs::path& reference, const CompareOptions& options) {
  const bool run_is_dir = fs::is_directory(run), ref_is_dir = fs::is_directory(reference);
  const Table a = read_table(run_is_dir ? run / "log.csv" : run);
  const Table b = read_table(ref_is_dir ? reference / "log.csv" : reference);

  CompareResult result;
  const auto& wall = sim::wall_clock_columns();
  auto is_wall = [&](const std::string& c) { return std::find(wall.begin(), wall.end(), c) != wall.end(); };
  std::vector<std::string> only_run, only_ref;
  for (const auto& c : a.header)
    if (std::find(b.header.begin(), b.header.end(), c) == b.header.end()) only_run.push_back(c);
  for (const auto& c : b.header)
    if (std::find(a.header.begin(), a.header.end(), c) == a.header.end()) only_ref.push_back(c);
  if (!only_run.empty() || !only_ref.empty()) {
    std::string msg = "different columns (expected the reference's columns, got";
    if (!only_run.empty()) msg += " extra " + only_run.front() + (only_run.size() > 1 ? " and " + std::to_string(only_run.size() - 1) + " more" : "");
    if (!only_run.empty() && !only_ref.empty()) msg += ",";
    if (!only_ref.empty()) msg += " missing " + only_ref.front() + (only_ref.size() > 1 ? " and " + std::to_string(only_ref.size() - 1) + " more" : "");
    throw InputError(a.path.string(), 1, 0, "", msg + " compared with " + b.path.string() + ")");
  }
  for (const auto& [column, tol] : options.per_column)
    if (std::find(b.header.begin(), b.header.end(), column) == b.header.end())
      throw InputError("--tol", 0, 0, column, "no such column in " + b.path.string());

  // Compare in the reference's column order; a column's index in each table by name.
  struct Column { std::string name; std::size_t in_run, in_ref; Tolerance tol; };
  std::vector<Column> columns;
  for (std::size_t j = 0; j < b.header.size(); ++j) {
    const auto& name = b.header[j];
    if (is_wall(name)) { result.excluded.push_back(name); continue; }
    const auto it = options.per_column.find(name);
    columns.push_back({name, static_cast<std::size_t>(std::find(a.header.begin(), a.header.end(), name) - a.header.begin()), j,
                       it == options.per_column.end() ? options.tolerance : it->second});
  }
  const auto t_col = std::find(b.header.begin(), b.header.end(), "t") - b.header.begin();
  result.columns = static_cast<int>(columns.size());
  result.run_rows = static_cast<int>(a.rows.size());
  result.reference_rows = static_cast<int>(b.rows.size());
  result.rows = std::min(result.run_rows, result.reference_rows);
  std::set<std::string> bad_columns;
  for (int i = 0; i < result.rows; ++i) {
    for (const auto& c : columns) {
      const std::string& x = a.rows[i][c.in_run];
      const std::string& y = b.rows[i][c.in_ref];
      double diff = 0.0, allowed = 0.0;
      if (cells_match(x, y, c.tol, &diff, &allowed)) continue;
      ++result.mismatched_cells;
      bad_columns.insert(c.name);
      if (!result.first)
        result.first = Divergence{i + 1, static_cast<std::size_t>(t_col) < b.header.size() ? b.rows[i][t_col] : "",
                                  c.name, x, y, diff, allowed};
    }
  }
  for (const auto& c : columns)
    if (bad_columns.count(c.name)) result.mismatched_columns.push_back(c.name);

  if (run_is_dir && ref_is_dir) {
    if (fs::exists(run / "scenario.resolved.yaml") && fs::exists(reference / "scenario.resolved.yaml")) {
      const auto la = csv::lines(io::read_file(run / "scenario.resolved.yaml"));
      const auto lb = csv::lines(io::read_file(reference / "scenario.resolved.yaml"));
      for (std::size_t i = 0; i < std::max(la.size(), lb.size()); ++i)
        if (i >= la.size() || i >= lb.size() || la[i] != lb[i]) { result.scenario_difference_line = static_cast<int>(i) + 1; break; }
    }
    if (fs::exists(run / "summary.json") && fs::exists(reference / "summary.json")) {
      std::map<std::string, nlohmann::json> sa, sb;
      try {
        flatten(nlohmann::json::parse(io::read_file(run / "summary.json")), "", sa);
        flatten(nlohmann::json::parse(io::read_file(reference / "summary.json")), "", sb);
      } catch (const nlohmann::json::exception& e) {
        throw InputError((run / "summary.json").string(), 0, 0, "", std::string("unreadable JSON (") + e.what() + ")");
      }
      std::set<std::string> keys;
      for (const auto& [k, v] : sa) keys.insert(k);
      for (const auto& [k, v] : sb) keys.insert(k);
      for (const auto& k : keys) {
        if (is_wall_clock_summary_key(k)) continue;
        const bool in_a = sa.count(k), in_b = sb.count(k);
        if (!in_a || !in_b) {
          result.summary_notes.push_back(k + " only in " + (in_a ? std::string("the run's") : std::string("the reference's")) + " summary.json");
          continue;
        }
        const auto& x = sa[k];
        const auto& y = sb[k];
        bool same = x == y;
        if (!same && x.is_number() && y.is_number()) {
          const double dx = x.get<double>(), dy = y.get<double>();
          same = std::abs(dx - dy) <= options.tolerance.atol + options.tolerance.rtol * std::abs(dy);
        }
        if (!same) result.summary_differences.push_back(k + ": run=" + text_of(x) + ", reference=" + text_of(y));
      }
    }
  }
  return result;
}

}  // namespace quadmpc::app
