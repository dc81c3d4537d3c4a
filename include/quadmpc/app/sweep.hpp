#pragma once
// `quadmpc sweep` and `quadmpc merge` (issue "Batch work"): the cartesian product of --set value
// lists (and seeds), with resumable, shardable output. A run whose backend runs in threads
// (riccati, solvers::runs_in_threads) flies in a worker thread of the sweep's process, with the
// controller design shared by the runs of one design (sim::DesignCache); the others (Ipopt: its
// sequential MUMPS is not thread-safe), and every run with --workers processes, fly in a child
// process `quadmpc run`. Both kinds write the same files and give the same rows.
//
//   DIR/sweep.json                what the sweep is (axes, seeds, scenario hash, shard)
//   DIR/sweep.csv                 one row per run of this shard, in index order
//   DIR/runs/<run_id>/            log.csv, summary.json, scenario.resolved.yaml of a finished run
//   DIR/runs/<run_id>.error       why a run failed (JSON), so a resume does not redo it
//   DIR/runs/.tmp-<run_id>-<pid>/ a run in progress (removed when a sweep starts)
//
// A run is finished iff runs/<run_id>/ exists: the worker writes into the .tmp folder and the
// sweep renames it after the flight succeeded. Nothing here prints.
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "quadmpc/app/commands.hpp"

namespace quadmpc::app {

/// FNV-1a, 64 bits (offset basis 0xcbf29ce484222325, prime 0x100000001b3) over the bytes.
std::uint64_t fnv1a64(std::string_view bytes);
/// 16 lower-case hex digits.
std::string hex64(std::uint64_t value);

/// Splits a --set value into its comma-separated values, ignoring commas inside [], {} and
/// quotes: "5,10,15" -> 3 values, "[1,2,3]" -> 1, "[1,2,3],[4,5,6]" -> 2.
std::vector<std::string> split_set_values(std::string_view value);

/// Seeds A..B (inclusive) or a single seed A.
struct SeedRange {
  std::uint64_t first = 1, last = 1;
};
SeedRange parse_seed_range(const std::string& text);  ///< throws InputError

/// Shard K of N (1-based K): the runs whose index % N == K - 1.
struct Shard {
  int k = 1, n = 1;
};
Shard parse_shard(const std::string& text);  ///< throws InputError

/// What the command line asked for.
struct SweepRequest {
  std::string scenario_path;       ///< empty: the embedded paper forest
  std::vector<std::string> sets;   ///< raw --set arguments, in order
  std::optional<SeedRange> seeds;
  Shard shard;
  int threads = 1;                 ///< threads resolving the runs' scenarios (the plan is the same at any count)
};

/// A swept key and its values (YAML text, as given).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

/// One run of the full product (every shard).
struct PlannedRun {
  int index = 0;                         ///< position in the product, axis 0 slowest, seed fastest
  std::vector<std::string> axis_values;  ///< one per axis
  std::uint64_t seed = 0;
  std::vector<std::string> overrides;    ///< the --set list that makes this run
  std::string resolved_yaml;             ///< to_yaml of the run's scenario; empty if invalid
  /// The scenario itself, for a run that flies in a worker thread (null otherwise): equal to
  /// load_scenario_string(resolved_yaml) (the loader's round trip), so the thread flies it
  /// without parsing the YAML again.
  std::shared_ptr<const Scenario> scenario;
  std::string invalid_reason;            ///< the loader's error when the scenario is invalid
  std::string id;                        ///< hex64(fnv1a64(resolved_yaml)), or of the overrides
  bool runs_in_threads = false;          ///< its backend may fly in a worker thread
};

/// The whole sweep, planned in the parent before any run starts.
struct SweepPlan {
  std::string source;                 ///< scenario path as given, or "<embedded paper.yaml>"
  std::string scenario_name;
  std::vector<SweepAxis> axes;
  std::vector<std::string> fixed;     ///< --set arguments with a single value
  std::optional<SeedRange> seeds;
  Shard shard;
  std::string base_hash;              ///< hex64 of the resolved scenario with the fixed overrides
  std::vector<PlannedRun> runs;       ///< every run, every shard, index order

  bool in_shard(int index) const { return index % shard.n == shard.k - 1; }
  /// sweep.json: the fields that must agree for a resume ("shard" too) or a merge (all but
  /// "shard"); "scenario" (the path) is informative only.
  nlohmann::json description() const;
  /// The default output folder: <scenario name>-sweep-<8 hex of the description>.
  std::filesystem::path default_out() const;
};

/// Plans the sweep. Throws InputError on a bad request (bad base scenario, malformed --set,
/// an axis on `seed`, two runs resolving to the same scenario). An axis value that makes the
/// scenario invalid is not an error here: that run gets invalid_reason and an error row.
SweepPlan plan_sweep(const SweepRequest& request);

/// The columns of sweep.csv: run_id, index, one per axis key, seed, status, error, metrics.
std::vector<std::string> sweep_columns(const std::vector<SweepAxis>& axes);
/// The metric columns (a subset of summary.json, solve_time_ms.* flattened).
const std::vector<std::string>& sweep_metric_columns();
/// Columns of sweep.csv that depend on the wall clock.
const std::vector<std::string>& sweep_wall_clock_columns();

/// One row of sweep.csv.
struct SweepRow {
  int index = 0;
  std::string id;
  std::vector<std::string> axis_values;
  std::uint64_t seed = 0;
  bool ok = false;
  std::string error;          ///< one line, empty when ok
  nlohmann::json summary;     ///< the metric columns' keys of the run's summary.json (null on error)
  bool resumed = false;       ///< finished (or failed) before this invocation
  bool recorded = true;       ///< finished or failed on disk (false: not run, or interrupted and not recorded)
};

/// CSV text of the rows (header included); null metrics are empty cells, booleans true/false,
/// numbers as the shortest text that reads back to the same double.
std::string sweep_csv(const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows);

/// How the sweep is going, for a progress line.
struct SweepProgress {
  int total = 0;      ///< runs in this shard
  int done = 0;       ///< finished or failed, including those found from a previous invocation
  int failed = 0;
  int running = 0;
  double elapsed_s = 0.0;
  std::optional<double> remaining_s;  ///< from the mean time of the runs finished so far
};

/// Where the runs fly (`--workers`).
enum class SweepWorkers {
  kThreads,    ///< worker threads of this process where the backend allows, child processes otherwise
  kProcesses,  ///< a child process `quadmpc run` per run (as before worker threads existed)
};
/// "threads" or "processes" (anything else: nullopt).
std::optional<SweepWorkers> parse_sweep_workers(const std::string& text);

struct SweepOptions {
  std::filesystem::path out;
  int jobs = 1;                       ///< runs at once (threads and child processes together)
  SweepWorkers workers = SweepWorkers::kThreads;
  /// When the pointee becomes a signal number (the CLI's SIGINT and SIGTERM handlers set it):
  /// no run starts any more, the flights in progress are abandoned (a thread's at its next step,
  /// a child by SIGTERM) and nothing of them is kept, sweep.csv is written from what finished,
  /// and the result says stopped_by. Null: never.
  const volatile std::sig_atomic_t* stop = nullptr;
  bool retry_failed = false;          ///< redo runs with a .error file
  std::filesystem::path executable;   ///< the quadmpc binary (default /proc/self/exe)
  LogFiles logs = LogFiles::kFull;    ///< what each run folder keeps (`--logs`); sweep.csv the same either way
};

struct SweepResult {
  std::vector<SweepRow> rows;         ///< this shard's runs, index order
  std::filesystem::path csv;
  int executed = 0;                   ///< runs started by this invocation
  int in_threads = 0;                 ///< of those, flown in worker threads
  std::size_t designs_computed = 0;   ///< shared designs the worker threads computed
  int stopped_by = 0;                 ///< the signal that stopped the sweep (0: it ran to the end)
};

/// Runs (or resumes) the sweep into options.out and writes sweep.csv. One failing run never
/// stops the others. Throws InputError when out holds a different sweep or is in use.
SweepResult run_sweep(const SweepPlan& plan, const SweepOptions& options,
                      const std::function<void(const SweepProgress&)>& on_progress = {});

struct MergeResult {
  std::filesystem::path csv;
  int rows = 0;
  int failed = 0;
  int shards = 0;
};

/// Joins the outputs of the shards 1..N of one sweep (each a DIR with sweep.json and
/// sweep.csv) into out/sweep.csv (rows in index order, as the unsharded sweep writes them) and
/// out/sweep.json. Throws InputError if they are not the shards of one sweep, or do not cover
/// every index exactly once.
MergeResult merge_sweeps(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out);

}  // namespace quadmpc::app
