#pragma once
// `quadmpc report SWEEP_DIR`: one page for a whole sweep (or merged shards). Per variant (each
// combination of the swept keys' values; seeds are the samples) the counts of goals, collisions,
// solver failures and fallbacks, and the distributions of min clearance, time to goal and solve
// time; as report.json, as a Markdown page, and as PNG figures drawn by scripts/report_figures
// (matplotlib). Nothing here prints.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace quadmpc::app {

/// The figures of report.json, from DIR/sweep.json (the axes) and DIR/sweep.csv (the rows).
/// Throws InputError (file, line) when DIR is not a sweep folder or its table is malformed.
nlohmann::json sweep_report(const std::filesystem::path& sweep_dir);

/// The Markdown page of a report: the table per variant and the figures that exist (names
/// relative to the page), or why they were not drawn.
std::string report_markdown(const nlohmann::json& report, const std::vector<std::string>& figures,
                            const std::string& figures_missing);

struct ReportOptions {
  std::filesystem::path out;          ///< default: SWEEP_DIR/report
  bool figures = true;                ///< false: report.json and report.md only (`--no-figures`)
  std::filesystem::path script;       ///< the figure script; empty: found (see find_report_script)
};

struct ReportResult {
  std::filesystem::path markdown, json;
  std::vector<std::filesystem::path> figures;  ///< PNGs written
  std::string figures_missing;                 ///< why no figures were drawn ("" when they were)
  int runs = 0, variants = 0;
};

/// Writes report.json, the figures and report.md into options.out (created; each file atomic).
ReportResult write_report(const std::filesystem::path& sweep_dir, const ReportOptions& options);

/// The file-name form of a swept key in goal_rate_<key>.png: every character but [A-Za-z0-9]
/// becomes '_' (controller.stage1.horizon -> controller_stage1_horizon).
std::string figure_key(const std::string& key);

/// scripts/report_figures: $QUADMPC_SCRIPTS/report_figures, else ../scripts/report_figures next
/// to this executable (build/quadmpc in a clone), else the source tree this binary was built from.
std::optional<std::filesystem::path> find_report_script();

}  // namespace quadmpc::app
