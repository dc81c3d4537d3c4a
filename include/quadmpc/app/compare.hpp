#pragma once
// `quadmpc compare RUN_DIR REFERENCE_DIR`: a run's log.csv against a stored reference, column by
// column with tolerances (issue "Batch work", regression against stored logs). Nothing here
// prints.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace quadmpc::app {

/// A numeric cell matches when |run - reference| <= atol + rtol * |reference|.
struct Tolerance {
  double rtol = 1e-6;
  double atol = 1e-9;
};

struct CompareOptions {
  Tolerance tolerance;                          ///< for every column without its own
  std::map<std::string, Tolerance> per_column;  ///< by column name
};

/// Parses "column=rtol:atol" (--tol). Throws InputError.
std::pair<std::string, Tolerance> parse_column_tolerance(const std::string& text);

/// The first cell outside tolerance.
struct Divergence {
  int row = 0;              ///< 1-based data row
  std::string t;            ///< the row's t cell ("" without a t column)
  std::string column;
  std::string run, reference;
  double difference = 0.0;  ///< |run - reference| (NaN for text cells)
  double allowed = 0.0;     ///< atol + rtol |reference|
};

struct CompareResult {
  int rows = 0;                      ///< data rows compared (the common rows)
  int run_rows = 0, reference_rows = 0;
  int columns = 0;                   ///< columns compared (wall-clock ones excluded)
  std::vector<std::string> excluded; ///< wall-clock columns left out
  int mismatched_cells = 0;
  std::vector<std::string> mismatched_columns;  ///< in log order
  std::optional<Divergence> first;
  std::optional<int> scenario_difference_line;  ///< first differing line of scenario.resolved.yaml
  std::vector<std::string> summary_differences; ///< "key: run=..., reference=..." (non-wall-clock)
  std::vector<std::string> summary_notes;       ///< keys only one summary has (a newer format): not a mismatch

  bool match() const { return mismatched_cells == 0 && run_rows == reference_rows && summary_differences.empty(); }
};

/// Compares run/log.csv with reference/log.csv (a folder or the log file itself), and their
/// summary.json values without the wall-clock ones when both folders have one (a key only one
/// of them has is a note, not a mismatch: summaries grow new metrics). Numbers equal
/// as doubles match whatever the tolerance (so do two "nan"); text cells must be equal.
/// Throws InputError on unusable input: a missing or unreadable file, different column sets,
/// a row with the wrong number of cells, a --tol column that is not in the log.
CompareResult compare_runs(const std::filesystem::path& run, const std::filesystem::path& reference,
                           const CompareOptions& options = {});

}  // namespace quadmpc::app
