#pragma once
// What the subcommands compute and write, apart from parsing the command line (src/cli) so
// that tests can call them directly. Nothing here prints.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "quadmpc/io/files.hpp"
#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/scenario/scenario.hpp"
#include "quadmpc/sim/closed_loop.hpp"
#include "quadmpc/sim/controller_design.hpp"

namespace quadmpc::app {

/// A scenario and where it came from (for error messages).
struct LoadedScenario {
  Scenario scenario;
  std::string source;  ///< file path, or "<embedded paper.yaml>"
  KeyLocations locations;  ///< where each key was set, for errors found later
};
/// Loads path (or the embedded paper scenario when path is empty) with the --set overrides.
LoadedScenario load(const std::string& path, const std::vector<std::string>& overrides);

/// `quadmpc analyze` as JSON and as text.
template <int NX>
nlohmann::json analysis_json(const Scenario& s, const sim::BasicControllerDesign<NX>& d);
template <int NX>
std::string analysis_text(const Scenario& s, const sim::BasicControllerDesign<NX>& d);



/// The fresh default output folder: ./<name>, else ./<name>-2, -3, ...
std::filesystem::path fresh_output_dir(const std::string& scenario_name);

/// Makes `dir` ready to hold a run's files, creating it if needed; bad input (an InputError at
/// --out naming the path and why) when it is an existing file or cannot be created.
void prepare_output_dir(const std::filesystem::path& dir);

/// Which files a run writes (`--logs`): full = log.csv, summary.json and scenario.resolved.yaml;
/// none = the summary and the resolved scenario only (Monte Carlo batches nobody reads logs of).
enum class LogFiles { kFull, kNone };
/// "full" or "none" (anything else: nullopt).
std::optional<LogFiles> parse_log_files(const std::string& text);

/// The summary's lines and the files written (`files`: names in dir, as write_run returns them).
std::string summary_text(const sim::Summary& s, const std::filesystem::path& out_dir,
                         const std::vector<std::string>& files, LogFiles logs = LogFiles::kFull);

/// Writes the run's files into dir (created if needed), each atomically, in this order:
/// scenario.resolved.yaml; with `full` log.csv, halfplanes.csv (with obstacles) and obstacles.csv
/// (when one moves); summary.json last. Returns the names written, in that order. flush: each
/// file's (a sweep's thread workers write without and flush the filesystem once at the end).
std::vector<std::string> write_run(const std::filesystem::path& dir, const Scenario& s, const sim::RunResult& r,
                                   LogFiles logs = LogFiles::kFull, io::Flush flush = io::Flush::kFsync);

}  // namespace quadmpc::app
