#pragma once
// Strict scenario loading: YAML text (+ --set overrides) -> Scenario, and back.
//
// Every key is optional (defaults in scenario.hpp); unknown keys, duplicate keys, wrong types,
// non-finite numbers, out-of-range values and YAML features the format does not use (aliases,
// tags, several documents) are errors. Every error is an InputError whose what() is one line:
//   "file:line:column: key.path: what is wrong (expected ..., got ...)"
// with 1-based line and column (columns count bytes). scenarios/README.md documents every key.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "quadmpc/common/error.hpp"
#include "quadmpc/scenario/scenario.hpp"

namespace quadmpc {

/// Reads and loads the scenario file at `path` (errors name the file as given), then applies
/// `overrides` ("key.path=value", see load_scenario_string) and validates the result.
Scenario load_scenario_file(const std::string& path,
                            const std::vector<std::string>& overrides = {});

/// Loads a scenario from YAML text. `source_name` is the file name used in error messages.
/// Each override is "key.path=value": the value is parsed as YAML (flow style, e.g.
/// "goal.position=[1, 2, 3]"); list elements are addressed by index ("obstacles.0.radius=0.7").
/// Overrides apply in order after the file (the last one setting a key wins), before the
/// semantic validation. Errors in override i (0-based) are reported as
/// "--set:<i+1>:<1 + byte offset in the argument>: ...".
Scenario load_scenario_string(const std::string& yaml_text, const std::string& source_name,
                              const std::vector<std::string>& overrides = {});

/// Where a key was last set (file or --set), 1-based; line 0 when it was never set.
struct KeyLocation {
  std::string source;
  int line = 0;
  int column = 0;
};

/// Positions of every key of a loaded scenario, for errors found after loading (e.g. a terminal
/// level above the computed c_max). locate() falls back to the first recorded key below, then
/// to the nearest recorded ancestor key, then to the source with line 0.
class KeyLocations {
 public:
  KeyLocations() = default;
  KeyLocations(std::string source, std::map<std::string, KeyLocation> entries)
      : source_(std::move(source)), entries_(std::move(entries)) {}
  KeyLocation locate(std::string key_path) const;
  /// An InputError at key_path's location.
  InputError error(const std::string& key_path, const std::string& message) const;

 private:
  std::string source_ = "<scenario>";
  std::map<std::string, KeyLocation> entries_;
};

/// load_scenario_string that also returns where each key was set.
Scenario load_scenario_string(const std::string& yaml_text, const std::string& source_name,
                              const std::vector<std::string>& overrides, KeyLocations* locations);
Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides,
                            KeyLocations* locations);

/// The paper's forest scenario: the embedded copy of scenarios/paper.yaml, loaded.
Scenario default_scenario();

/// The text of scenarios/paper.yaml embedded in the library (byte-for-byte copy).
const std::string& default_scenario_yaml();

/// The fully resolved scenario, every key, in the loader's format. Round-trips exactly:
/// load_scenario_string(to_yaml(s), ...) == s for any valid s.
std::string to_yaml(const Scenario& scenario);

/// Semantic checks (ranges, counts, start and goal outside the inflated obstacles, observer
/// eigenvalues). Throws InputError naming `source`, with line and column 0 (a Scenario built
/// in code has no positions; the loaders report the file position instead).
void validate_scenario(const Scenario& scenario, const std::string& source);

/// Exact field-by-field equality (doubles compared with ==).
bool operator==(const Scenario& a, const Scenario& b);

}  // namespace quadmpc
