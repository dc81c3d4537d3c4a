// libFuzzer target for the scenario loader and the --set parser (issue 7, "Bad input").
//
// The input is split at NUL bytes (which the loader rejects anyway, so no YAML is lost): the
// first part is the YAML text, up to four further parts are "--set" override strings. A load
// may fail only with an InputError; any other exception, a crash or a sanitizer report is a
// finding. A successful load must also round-trip: loading to_yaml(s) gives s back, and
// to_yaml of that is the same text (so scenario.resolved.yaml reproduces the run).
//
// Build and run: scripts/fuzz.sh [SECONDS] (CMake option QUADMPC_FUZZ, clang++ only).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "quadmpc/common/error.hpp"
#include "quadmpc/scenario/loader.hpp"

namespace {

constexpr std::size_t kMaxOverrides = 4;

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_scenario finding: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t nul = input.find('\0', start);
    if (nul == std::string::npos || parts.size() == kMaxOverrides) {
      parts.push_back(input.substr(start));
      break;
    }
    parts.push_back(input.substr(start, nul - start));
    start = nul + 1;
  }
  const std::string yaml = parts.front();
  const std::vector<std::string> overrides(parts.begin() + 1, parts.end());

  quadmpc::Scenario scenario;
  try {
    scenario = quadmpc::load_scenario_string(yaml, "fuzz.yaml", overrides);
  } catch (const quadmpc::InputError& e) {
    const std::string line = e.what();
    if (line.find('\n') != std::string::npos) finding("error message is not one line", line);
    return 0;
  } catch (const std::exception& e) {
    finding("exception other than InputError", e.what());
  } catch (...) {
    finding("non-standard exception", "?");
  }

  const std::string resolved = quadmpc::to_yaml(scenario);
  try {
    const quadmpc::Scenario again = quadmpc::load_scenario_string(resolved, "resolved.yaml");
    if (!(again == scenario)) finding("round trip changed the scenario", resolved);
    if (quadmpc::to_yaml(again) != resolved) finding("round trip changed the text", resolved);
  } catch (const quadmpc::InputError& e) {
    finding("resolved scenario does not load", std::string(e.what()) + "\n" + resolved);
  }
  return 0;
}
