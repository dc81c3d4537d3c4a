#include "quadmpc/app/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstring>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/csv.hpp"
#include "app/sweep_files.hpp"
#include "quadmpc/common/error.hpp"
#include "quadmpc/io/files.hpp"
#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/sim/closed_loop.hpp"
#include "quadmpc/sim/design_cache.hpp"
#include "quadmpc/solvers/qp_solver.hpp"

namespace fs = std::filesystem;

namespace quadmpc::app {

namespace {

constexpr std::size_t kMaxRuns = 1'000'000;
constexpr std::size_t kMaxStderrKept = 4000;  // bytes of a failed child's stderr kept in .error
constexpr int kExitCannotStart = 126;  // 126, 127: the child could not become `quadmpc run`

std::optional<int> parse_positive_int(std::string_view s) {
  int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v < 1) return std::nullopt;
  return v;
}

std::string cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number_float()) return io::format_double(v.get<double>());
  if (v.is_string()) return csv::quote(v.get<std::string>());
  return csv::quote(v.dump());
}

/// summary.json value of a metric column (solve_time_<stat>_ms -> solve_time_ms.<stat>).
nlohmann::json metric(const nlohmann::json& summary, const std::string& column) {
  static const std::string prefix = "solve_time_", suffix = "_ms";
  if (column.starts_with(prefix) && column.ends_with(suffix) && column.size() > prefix.size() + suffix.size()) {
    const std::string stat = column.substr(prefix.size(), column.size() - prefix.size() - suffix.size());
    const auto it = summary.find("solve_time_ms");
    if (it != summary.end() && it->contains(stat)) return (*it)[stat];
    return nullptr;
  }
  const auto it = summary.find(column);
  return it == summary.end() ? nlohmann::json(nullptr) : *it;
}

/// The first non-empty line of text, trimmed.
std::string first_line(const std::string& text) {
  for (const auto& line : csv::lines(text)) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos) continue;
    const auto e = line.find_last_not_of(" \t\r");
    return line.substr(b, e - b + 1);
  }
  return "";
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (std::size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size())
    s.replace(pos, from.size(), to);
}

/// An exclusive lock on out/.lock held for the life of the process (released by the kernel
/// when the process ends, however it ends).
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) {
    const fs::path p = dir / ".lock";
    fd_ = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(dir.string(), 0, 0, "", "cannot create the lock file .lock");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError(dir.string(), 0, 0, "", "another sweep is running in this folder");
    }
  }
  ~FolderLock() { ::close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

/// A child `quadmpc run` in flight.
struct Child {
  pid_t pid = -1;
  std::size_t run = 0;  // position in the shard's run list
  fs::path tmp, stderr_path;
  std::chrono::steady_clock::time_point started;
};

std::string signal_text(int sig) {
  const char* name = ::strsignal(sig);
  return "signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : std::string());
}

bool is_interruption(int sig) { return sig == SIGKILL || sig == SIGTERM || sig == SIGINT || sig == SIGHUP; }

/// How a flight ended, in a child's terms: exited with a code (0 done, 2 bad input, 1 internal
/// error) and what it wrote on stderr, or stopped by a signal.
struct FlightEnd {
  bool exited = true;
  int code = 0;
  int signal = 0;
  std::string err_text;
};

struct FlightCancelled {};

/// A run folder whose summary.json and scenario.resolved.yaml hold something. A folder is
/// renamed into place only when complete, so only a power loss (files written without a flush,
/// see write_run) can leave one that is not.
bool finished_folder(const fs::path& dir) {
  std::error_code ec;
  for (const char* name : {"summary.json", "scenario.resolved.yaml"}) {
    const auto size = fs::file_size(dir / name, ec);
    if (ec || size == 0) return false;
  }
  return true;
}

/// What the child `quadmpc run scenario.resolved.yaml --out tmp --quiet [--logs none]` does, in
/// this thread: load, design (the shared part from `designs`), fly, write. Cancelled at the next
/// step once `cancel` holds a signal number (then nothing is kept: the caller removes tmp).
FlightEnd fly_here(const PlannedRun& r, const fs::path& tmp, LogFiles logs, sim::DesignCache& designs,
                   const std::atomic<int>& cancel) {
  try {
    // The planned scenario (the loader's round trip of resolved_yaml); the YAML is parsed here
    // only without one, or for the key positions of a design that fails.
    KeyLocations where;
    Scenario parsed;
    if (!r.scenario) parsed = load_scenario_string(r.resolved_yaml, "scenario.resolved.yaml", {}, &where);
    const Scenario& s = r.scenario ? *r.scenario : parsed;
    sim::visit_model(s.controller.model, [&](auto nx) {
      const auto design = [&] {
        try {
          return designs.design<nx()>(s, where);
        } catch (const InputError&) {
          if (!r.scenario) throw;  // parsed here: the positions are in `where` already
          load_scenario_string(r.resolved_yaml, "scenario.resolved.yaml", {}, &where);
          return designs.design<nx()>(s, where);  // throws again, now with the positions
        }
      }();
      const auto result = sim::run_closed_loop(s, design, [&](const sim::LogRow&, const auto&) {
        if (cancel.load(std::memory_order_relaxed) != 0) throw FlightCancelled{};
      });
      write_run(tmp, s, result, logs, io::Flush::kNone);  // flushed once, when the sweep ends
    });
    return {};
  } catch (const FlightCancelled&) {
    return {false, 0, cancel.load(), ""};
  } catch (const InputError& e) {
    return {true, 2, 0, std::string(e.what()) + "\n"};
  } catch (const std::exception& e) {
    return {true, 1, 0, std::string("quadmpc: internal error: ") + e.what() + "\n"};
  }
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hex64(std::uint64_t value) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, value >>= 4) s[i] = digits[value & 0xf];
  return s;
}

std::vector<std::string> split_set_values(std::string_view value) {
  std::vector<std::string> out(1);
  int depth = 0;
  char quote = 0;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const char c = value[i];
    if (quote) {
      if (c == '\\' && quote == '"' && i + 1 < value.size()) { out.back() += c; out.back() += value[++i]; continue; }
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    } else if (c == ',' && depth == 0) {
      out.emplace_back();
      continue;
    }
    out.back() += c;
  }
  return out;
}

std::optional<SweepWorkers> parse_sweep_workers(const std::string& text) {
  if (text == "threads") return SweepWorkers::kThreads;
  if (text == "processes") return SweepWorkers::kProcesses;
  return std::nullopt;
}

SeedRange parse_seed_range(const std::string& text) {
  const auto dots = text.find("..");
  const auto a = parse_u64(text.substr(0, dots));
  const auto b = dots == std::string::npos ? a : parse_u64(text.substr(dots + 2));
  if (!a || !b || *b < *a)
    throw InputError("--seeds", 0, 0, "", "expected A..B with integers 0 <= A <= B, or one seed A, got '" + text + "'");
  if (*b - *a >= kMaxRuns) throw InputError("--seeds", 0, 0, "", "too many seeds (at most 1000000)");
  return {*a, *b};
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto k = slash == std::string::npos ? std::nullopt : parse_positive_int(text.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : parse_positive_int(text.substr(slash + 1));
  if (!k || !n || *k > *n)
    throw InputError("--shard", 0, 0, "", "expected K/N with integers 1 <= K <= N, got '" + text + "'");
  return {*k, *n};
}

nlohmann::json SweepPlan::description() const {
  nlohmann::json axes_json = nlohmann::json::array();
  for (const auto& a : axes) axes_json.push_back({{"key", a.key}, {"values", a.values}});
  std::string ids;
  for (const auto& r : runs) ids += r.id + "\n";
  nlohmann::json j;
  j["format"] = kFormat;
  j["scenario"] = source;
  j["scenario_name"] = scenario_name;
  j["base_scenario_fnv1a64"] = base_hash;
  j["fixed"] = fixed;
  j["axes"] = axes_json;
  j["seeds"] = seeds ? nlohmann::json{{"first", seeds->first}, {"last", seeds->last}} : nlohmann::json(nullptr);
  j["runs"] = runs.size();
  j["run_ids_fnv1a64"] = hex64(fnv1a64(ids));
  j["shard"] = {{"k", shard.k}, {"n", shard.n}};
  return j;
}

fs::path SweepPlan::default_out() const {
  nlohmann::json d = description();
  d.erase("scenario");
  return scenario_name + "-sweep-" + hex64(fnv1a64(d.dump())).substr(0, 8);
}

SweepPlan plan_sweep(const SweepRequest& request) {
  SweepPlan plan;
  plan.seeds = request.seeds;
  plan.shard = request.shard;
  std::string text;
  if (request.scenario_path.empty()) {
    plan.source = "<embedded paper.yaml>";
    text = default_scenario_yaml();
  } else {
    plan.source = request.scenario_path;
    load_scenario_file(request.scenario_path);  // the loader's messages for a missing or bad file
    text = io::read_file(request.scenario_path);
  }

  // Which --set arguments are axes; the rest are fixed. Position i of each --set is kept so
  // the runs apply their overrides in command-line order.
  std::vector<int> axis_of(request.sets.size(), -1);
  std::vector<std::vector<std::size_t>> value_offsets;  // byte offset of each axis value in its --set
  std::set<std::string> axis_keys;
  for (std::size_t i = 0; i < request.sets.size(); ++i) {
    const std::string& arg = request.sets[i];
    const auto eq = arg.find('=');
    if (eq == std::string::npos) { plan.fixed.push_back(arg); continue; }  // the loader reports it
    auto values = split_set_values(std::string_view(arg).substr(eq + 1));
    if (values.size() == 1) { plan.fixed.push_back(arg); continue; }
    const std::string key = arg.substr(0, eq);
    const int line = static_cast<int>(i) + 1;
    if (key == "seed")
      throw InputError("--set", line, 1, key, "sweep seeds with --seeds A..B (expected one value, got a list)");
    if (!axis_keys.insert(key).second)
      throw InputError("--set", line, 1, key, "swept twice (expected one value list per key)");
    std::size_t offset = eq + 1;
    value_offsets.emplace_back();
    for (const auto& v : values) {
      if (v.find_first_not_of(" \t") == std::string::npos)
        throw InputError("--set", line, static_cast<int>(offset) + 1, key, "empty value in the list (expected v1,v2,...)");
      value_offsets.back().push_back(offset);
      offset += v.size() + 1;
    }
    axis_of[i] = static_cast<int>(plan.axes.size());
    plan.axes.push_back({key, std::move(values)});
  }

  const Scenario base = load_scenario_string(text, plan.source, plan.fixed);
  const std::string base_yaml = to_yaml(base);
  plan.scenario_name = base.name;
  plan.base_hash = hex64(fnv1a64(base_yaml));

  std::size_t total = plan.seeds ? static_cast<std::size_t>(plan.seeds->last - plan.seeds->first + 1) : 1;
  for (const auto& a : plan.axes) {
    total *= a.values.size();
    if (total > kMaxRuns) throw InputError("--set", 0, 0, "", "too many runs (at most 1000000)");
  }

  const std::size_t seeds_count = plan.seeds ? plan.seeds->last - plan.seeds->first + 1 : 1;
  plan.runs.resize(total);
  auto plan_one = [&](std::size_t index) {
    PlannedRun& run = plan.runs[index];
    run.index = static_cast<int>(index);
    std::vector<std::size_t> digit(plan.axes.size(), 0);  // mixed-radix digits, axis 0 slowest
    std::size_t rest = index / seeds_count;
    for (int a = static_cast<int>(plan.axes.size()) - 1; a >= 0; --a) {
      digit[a] = rest % plan.axes[a].values.size();
      rest /= plan.axes[a].values.size();
    }
    for (std::size_t a = 0; a < plan.axes.size(); ++a) run.axis_values.push_back(plan.axes[a].values[digit[a]]);
    for (std::size_t i = 0; i < request.sets.size(); ++i) {
      if (axis_of[i] < 0) run.overrides.push_back(request.sets[i]);
      else run.overrides.push_back(plan.axes[axis_of[i]].key + "=" + run.axis_values[axis_of[i]]);
    }
    run.seed = base.seed;
    if (plan.seeds) {
      run.seed = plan.seeds->first + index % seeds_count;
      run.overrides.push_back("seed=" + std::to_string(run.seed));
    }
    try {
      const Scenario s = load_scenario_string(text, plan.source, run.overrides);
      run.resolved_yaml = to_yaml(s);
      run.seed = s.seed;
      run.runs_in_threads = solvers::runs_in_threads(s.controller.solver);
      if (run.runs_in_threads) run.scenario = std::make_shared<const Scenario>(s);
      run.id = hex64(fnv1a64(run.resolved_yaml));
    } catch (const InputError& e) {
      run.invalid_reason = e.what();
      // The loader saw "key=value"; point into the --set argument as the user wrote it.
      const int line = e.line();
      if (e.source() == "--set" && line >= 1 && line <= static_cast<int>(request.sets.size()) && axis_of[line - 1] >= 0) {
        const int a = axis_of[line - 1];
        const int value_start = static_cast<int>(plan.axes[a].key.size()) + 2;  // 1-based column of the value
        if (e.column() >= value_start)
          run.invalid_reason = InputError(e.source(), line, e.column() - value_start + 1 + static_cast<int>(value_offsets[a][digit[a]]),
                                          e.key_path(), e.message()).what();
      }
      std::string key = "invalid run\n" + base_yaml;
      for (const auto& o : run.overrides) key += "\n--set " + o;
      run.id = hex64(fnv1a64(key));
    }
  };
  // Resolving the scenarios is most of the planning (about 0.3 ms a run): spread over threads,
  // each run written by one thread only; the plan is the same at any count.
  const std::size_t threads = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1, request.threads)), 1, total);
  if (threads == 1) {
    for (std::size_t index = 0; index < total; ++index) plan_one(index);
  } else {
    std::vector<std::exception_ptr> failures(threads);
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        try {
          for (std::size_t index = t; index < total; index += threads) plan_one(index);
        } catch (...) {
          failures[t] = std::current_exception();
        }
      });
    for (auto& th : pool) th.join();
    for (const auto& f : failures)
      if (f) std::rethrow_exception(f);
  }
  std::map<std::string, int> index_of_id;
  for (const PlannedRun& run : plan.runs) {
    const auto [it, fresh] = index_of_id.emplace(run.id, run.index);
    if (!fresh)
      throw InputError("--set", 0, 0, "",
                       "runs " + std::to_string(it->second) + " and " + std::to_string(run.index) +
                           " of the sweep resolve to the same scenario (expected distinct values on each axis)");
  }
  return plan;
}

std::vector<std::string> sweep_columns(const std::vector<SweepAxis>& axes) {
  std::vector<std::string> c{"run_id", "index"};
  for (const auto& a : axes) c.push_back(a.key);
  for (const char* s : {"seed", "status", "error"}) c.push_back(s);
  for (const auto& m : sweep_metric_columns()) c.push_back(m);
  return c;
}

const std::vector<std::string>& sweep_metric_columns() {
  static const std::vector<std::string> c{
      "reached_goal", "time_to_goal", "steps_to_goal", "final_position_error", "steady_state_error",
      "min_clearance", "collisions", "max_tilt", "max_yaw", "solver_failures", "fallbacks",
      "solve_time_mean_ms", "solve_time_p50_ms", "solve_time_p95_ms", "solve_time_max_ms",
      "wall_time_s", "steps", "stage2_start_time", "disturbance_estimate_error", "state_estimate_rmse",
      "hover_position_error_rms", "wind_estimate_error_rms", "tracking_cost"};
  return c;
}

const std::vector<std::string>& sweep_wall_clock_columns() {
  static const std::vector<std::string> c{"solve_time_mean_ms", "solve_time_p50_ms", "solve_time_p95_ms",
                                          "solve_time_max_ms", "wall_time_s"};
  return c;
}

std::string sweep_csv(const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows) {
  std::string out;
  const auto columns = sweep_columns(axes);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) out += ',';
    out += csv::quote(columns[i]);
  }
  out += '\n';
  auto add = [&out](const std::string& c) {
    out += ',';
    out += c;
  };
  for (const auto& r : rows) {
    out += r.id;
    add(std::to_string(r.index));
    for (const auto& v : r.axis_values) add(csv::quote(v));
    add(std::to_string(r.seed));
    add(r.ok ? "ok" : "error");
    add(csv::quote(r.error));
    for (const auto& m : sweep_metric_columns()) add(r.ok ? cell(metric(r.summary, m)) : std::string());
    out += '\n';
  }
  return out;
}

SweepResult run_sweep(const SweepPlan& plan, const SweepOptions& options,
                      const std::function<void(const SweepProgress&)>& on_progress) {
  const fs::path runs_dir = options.out / "runs";
  std::error_code ec;
  fs::create_directories(runs_dir, ec);
  if (ec) throw InputError(options.out.string(), 0, 0, "", "cannot create the output folder (" + ec.message() + ")");
  const FolderLock lock(options.out);

  const fs::path json_path = options.out / "sweep.json";
  const nlohmann::json description = plan.description();
  if (fs::exists(json_path)) {
    const auto previous = read_json(json_path);
    const std::string diff = first_difference(previous, description, {"scenario"});
    if (!diff.empty())
      throw InputError(json_path.string(), 0, 0, diff,
                       "this folder holds a different sweep (expected the same command to resume it, "
                       "or another --out)");
  } else {
    io::write_file_atomic(json_path, description.dump(2) + "\n");
  }

  // Leftovers of an interrupted invocation, never kept: run folders in progress, and the
  // temporary files of write_file_atomic (".<name>.tmp.<pid>").
  auto leftover = [](const fs::path& p) {
    const std::string name = p.filename().string();
    return name.starts_with(".tmp-") || (name.starts_with(".") && name.find(".tmp.") != std::string::npos);
  };
  for (const fs::path& dir : {options.out, runs_dir})
    for (const auto& entry : fs::directory_iterator(dir))
      if (leftover(entry.path())) fs::remove_all(entry.path());

  std::vector<const PlannedRun*> mine;
  for (const auto& r : plan.runs)
    if (plan.in_shard(r.index)) mine.push_back(&r);

  // /proc/self/exe, not the path it points to: every run of this invocation executes the very
  // binary of the parent, even if a rebuild replaces the file meanwhile.
  const fs::path exe = options.executable.empty() ? fs::path("/proc/self/exe") : options.executable;
  auto final_dir = [&](const PlannedRun& r) { return runs_dir / r.id; };
  auto error_file = [&](const PlannedRun& r) { return runs_dir / (r.id + ".error"); };
  auto record_error = [&](const PlannedRun& r, const std::string& error, const nlohmann::json& details) {
    nlohmann::json j = details;
    j["error"] = error;
    j["index"] = r.index;
    j["overrides"] = r.overrides;  // with the sweep's scenario, what reproduces the failure
    io::write_file_atomic(error_file(r), j.dump(2) + "\n");
  };

  SweepResult result;
  std::vector<std::string> interrupted(mine.size());  // errors not recorded on disk
  std::vector<bool> resumed(mine.size(), false);
  std::vector<std::size_t> todo;
  SweepProgress progress;
  progress.total = static_cast<int>(mine.size());
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const PlannedRun& r = *mine[i];
    if (fs::is_directory(final_dir(r))) {
      if (finished_folder(final_dir(r))) { resumed[i] = true; ++progress.done; continue; }
      fs::remove_all(final_dir(r));  // renamed, but its files lost (a power loss before the flush)
    }
    if (fs::exists(error_file(r))) {
      if (!options.retry_failed) { resumed[i] = true; ++progress.done; ++progress.failed; continue; }
      fs::remove(error_file(r));
    }
    if (!r.invalid_reason.empty()) {
      record_error(r, r.invalid_reason, {{"exit_status", nullptr}, {"stage", "plan"}});
      ++progress.done;
      ++progress.failed;
      continue;
    }
    todo.push_back(i);
  }

  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  int finished_here = 0;
  auto report = [&] {
    if (!on_progress) return;
    progress.elapsed_s = elapsed();
    const int left = progress.total - progress.done;
    if (finished_here > 0) progress.remaining_s = left * progress.elapsed_s / finished_here;
    on_progress(progress);
  };

  std::size_t next = 0;
  const int jobs = std::max(1, options.jobs);
  const pid_t parent = ::getpid();
  auto tmp_dir = [&](const PlannedRun& r) { return runs_dir / (".tmp-" + r.id + "-" + std::to_string(parent)); };
  auto stop_signal = [&]() -> int { return options.stop ? static_cast<int>(*options.stop) : 0; };

  // How a flight ended, whichever worker flew it: as a child's wait status says it.
  auto settle = [&](std::size_t i, const fs::path& tmp, const FlightEnd& end) {
    const PlannedRun& r = *mine[i];
    std::string err_text = end.err_text;
    replace_all(err_text, tmp.string() + "/", "");
    bool failed = true;
    if (end.exited && end.code == 0) {
      std::string problem;
      if (!fs::exists(tmp / "summary.json") || (options.logs == LogFiles::kFull && !fs::exists(tmp / "log.csv")))
        problem = options.logs == LogFiles::kFull ? "quadmpc run wrote no summary.json or log.csv"
                                                  : "quadmpc run wrote no summary.json";
      else if (io::read_file(tmp / "scenario.resolved.yaml") != r.resolved_yaml)
        problem = "quadmpc run resolved the scenario differently from the sweep (to_yaml does not round-trip)";
      if (problem.empty()) {
        fs::rename(tmp, final_dir(r));
        failed = false;
      } else {
        record_error(r, problem, {{"exit_status", 0}});
      }
    } else if (end.exited && end.code >= kExitCannotStart) {
      // Not the run's fault (the binary could not be executed or /dev/null opened): not
      // recorded, so the next invocation tries again.
      std::string line = first_line(err_text);
      if (line.empty()) line = "could not start quadmpc run (exit status " + std::to_string(end.code) + ")";
      interrupted[i] = line + "; not recorded: run the sweep again";
    } else if (end.exited) {
      std::string line = first_line(err_text);
      if (line.empty()) line = "quadmpc run exited with status " + std::to_string(end.code);
      record_error(r, line, {{"exit_status", end.code}, {"stderr", err_text.substr(0, kMaxStderrKept)}});
    } else if (is_interruption(end.signal)) {
      interrupted[i] = "interrupted by " + signal_text(end.signal) + "; not recorded: run the sweep again to finish it";
    } else {
      std::string line = "crashed: " + signal_text(end.signal);
      if (const std::string first = first_line(err_text); !first.empty()) line += ": " + first;
      record_error(r, line, {{"signal", end.signal}, {"stderr", err_text.substr(0, kMaxStderrKept)}});
    }
    fs::remove_all(tmp);
    --progress.running;
    ++progress.done;
    ++finished_here;
    if (failed) ++progress.failed;
  };

  // Child processes: `quadmpc run` on the resolved scenario.
  std::vector<Child> running;
  auto spawn = [&](std::size_t i) {
    const PlannedRun& r = *mine[i];
    Child c;
    c.run = i;
    c.tmp = tmp_dir(r);
    c.stderr_path = c.tmp.string() + ".stderr";
    fs::create_directories(c.tmp);
    const fs::path scenario_file = c.tmp / "scenario.resolved.yaml";
    io::write_file_atomic(scenario_file, r.resolved_yaml);
    std::vector<std::string> args{exe.string(), "run", scenario_file.string(), "--out", c.tmp.string(), "--quiet"};
    if (options.logs == LogFiles::kNone) {
      args.push_back("--logs");
      args.push_back("none");
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const std::string err = c.stderr_path.string();
    c.started = std::chrono::steady_clock::now();
    c.pid = ::fork();
    if (c.pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
    if (c.pid == 0) {
      // Only async-signal-safe calls until exec. The child dies with the sweep.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
      const int in = ::open("/dev/null", O_RDONLY);
      const int out = ::open("/dev/null", O_WRONLY);
      const int errfd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (in < 0 || out < 0 || errfd < 0) ::_exit(kExitCannotStart);
      ::dup2(in, 0);
      ::dup2(out, 1);
      ::dup2(errfd, 2);
      ::execv(argv[0], argv.data());
      const char msg[] = "quadmpc sweep: cannot execute the quadmpc binary\n";
      [[maybe_unused]] const auto n = ::write(2, msg, sizeof msg - 1);
      ::_exit(kExitCannotStart + 1);
    }
    ++result.executed;
    ++progress.running;
    running.push_back(std::move(c));
  };
  auto reap = [&] {
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      if (::waitpid(it->pid, &status, WNOHANG) != it->pid) { ++it; continue; }
      FlightEnd end;
      end.exited = WIFEXITED(status);
      end.code = end.exited ? WEXITSTATUS(status) : 0;
      end.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
      try { end.err_text = io::read_file(it->stderr_path); } catch (const std::runtime_error&) {}
      fs::remove(it->stderr_path);
      settle(it->run, it->tmp, end);
      it = running.erase(it);
      reaped = true;
    }
    return reaped;
  };

  // Worker threads: as many as --jobs, started when the first run for them is there; each flies
  // one run at a time (queue -> fly_here -> finished); the files are settled here.
  struct ThreadRun {
    std::size_t run = 0;
    fs::path tmp;
    FlightEnd end;
  };
  std::mutex mutex;
  std::condition_variable wake_workers, wake_sweep;
  std::deque<ThreadRun> queue, finished;
  bool closing = false;
  std::atomic<int> cancel{0};
  sim::DesignCache designs;
  std::vector<std::thread> workers;
  auto worker = [&] {
    std::unique_lock lock(mutex);
    for (;;) {
      wake_workers.wait(lock, [&] { return closing || !queue.empty(); });
      if (queue.empty()) return;
      ThreadRun t = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      t.end = fly_here(*mine[t.run], t.tmp, options.logs, designs, cancel);
      lock.lock();
      finished.push_back(std::move(t));
      wake_sweep.notify_one();
    }
  };
  auto stop_workers = [&] {
    {
      const std::lock_guard lock(mutex);
      closing = true;
    }
    wake_workers.notify_all();
    for (auto& w : workers) w.join();
    workers.clear();
  };
  auto dispatch = [&](std::size_t i) {
    const PlannedRun& r = *mine[i];
    if (options.workers == SweepWorkers::kProcesses || !r.runs_in_threads) return spawn(i);
    ThreadRun t{i, tmp_dir(r), {}};
    fs::create_directories(t.tmp);
    if (static_cast<int>(workers.size()) < jobs) workers.emplace_back(worker);
    {
      const std::lock_guard lock(mutex);
      queue.push_back(std::move(t));
    }
    wake_workers.notify_one();
    ++result.executed;
    ++result.in_threads;
    ++progress.running;
  };

  try {
    report();
    auto last_report = std::chrono::steady_clock::now();
    while (next < todo.size() || progress.running > 0) {
      if (const int sig = stop_signal(); sig != 0 && result.stopped_by == 0) {
        result.stopped_by = sig;  // abandon: no new run, the flights in progress stopped
        next = todo.size();
        cancel = sig;
        for (const auto& c : running) ::kill(c.pid, SIGTERM);
      }
      while (next < todo.size() && progress.running < jobs) dispatch(todo[next++]);
      std::deque<ThreadRun> done;
      {
        std::unique_lock lock(mutex);
        // Children are polled; threads say when they finish.
        wake_sweep.wait_for(lock, running.empty() ? std::chrono::milliseconds(100) : std::chrono::milliseconds(5),
                            [&] { return !finished.empty(); });
        done.swap(finished);
      }
      bool changed = !done.empty();
      for (const auto& t : done) settle(t.run, t.tmp, t.end);
      changed = reap() || changed;
      if (changed || std::chrono::steady_clock::now() - last_report > std::chrono::milliseconds(250)) {
        report();
        last_report = std::chrono::steady_clock::now();
      }
    }
  } catch (...) {
    cancel = SIGTERM;
    stop_workers();
    throw;
  }
  stop_workers();
  result.designs_computed = designs.computed();
  // The thread workers' files were written without a flush each: one for all of them (a
  // folder left empty by a power loss before it is redone on resume, see below).
  if (result.in_threads > 0) io::flush_filesystem(runs_dir);

  // The table, from what is on disk: the same whether this invocation ran the runs or found them.
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const PlannedRun& r = *mine[i];
    SweepRow row;
    row.index = r.index;
    row.id = r.id;
    row.axis_values = r.axis_values;
    row.seed = r.seed;
    row.resumed = resumed[i];
    if (fs::is_directory(final_dir(r))) {
      try {
        // Only what sweep.csv shows: a table of many runs stays small (about 1 KB per run).
        const auto summary = nlohmann::json::parse(io::read_file(final_dir(r) / "summary.json"));
        row.summary = nlohmann::json::object();
        for (const auto& m : sweep_metric_columns())
          if (const auto it = summary.find(m); it != summary.end()) row.summary[m] = *it;
        if (const auto it = summary.find("solve_time_ms"); it != summary.end()) row.summary["solve_time_ms"] = *it;
        row.ok = true;
      } catch (const std::exception&) {
        row.error = "runs/" + r.id + "/summary.json is unreadable";
      }
    } else if (fs::exists(error_file(r))) {
      try {
        row.error = read_json(error_file(r)).value("error", std::string("unknown error"));
      } catch (const InputError&) {
        row.error = "runs/" + r.id + ".error is unreadable";
      }
    } else {
      row.error = interrupted[i].empty() ? "not run" : interrupted[i];
      row.recorded = false;
    }
    result.rows.push_back(std::move(row));
  }
  result.csv = options.out / "sweep.csv";
  io::write_file_atomic(result.csv, sweep_csv(plan.axes, result.rows));
  return result;
}

}  // namespace quadmpc::app
