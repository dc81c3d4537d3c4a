// Regression against stored logs: every shipped scenario (scenarios/*.yaml) re-run as
// scripts/batch/regen_reference.sh ran it, then `quadmpc compare` with tests/reference/<name>/.
// A scenario without a reference fails (it is not skipped). See tests/reference/README.md.
#include <gtest/gtest.h>

#include "batch/batch_test_util.hpp"

using namespace batch_test;

namespace {

constexpr const char* kReferenceDuration = "10";  // as in scripts/batch/regen_reference.sh
// The simulation is deterministic: on the machine and build that made the references the logs
// are equal to the last bit. The tolerances leave room for another compiler or libm.
constexpr const char* kTolerances = "--rtol 1e-6 --atol 1e-8";

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(source_path("scenarios")))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem());
  std::sort(names.begin(), names.end());
  return names;
}

class Reference : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(Reference, RerunMatchesTheStoredLog) {
  const std::string name = GetParam();
  const fs::path reference = source_path("tests/reference/" + name);
  ASSERT_TRUE(fs::exists(reference / "log.csv"))
      << "no reference for scenarios/" << name << ".yaml: run scripts/batch/regen_reference.sh";
  const fs::path out = fresh_dir("reference_" + name);
  const Result run = cli("run " + source_path("scenarios/" + name + ".yaml") + " --set duration=" +
                         kReferenceDuration + " --out " + out.string() + " --quiet");
  ASSERT_EQ(run.status, 0) << run.err;
  const Result cmp = cli("compare " + out.string() + " " + reference.string() + " " + kTolerances);
  EXPECT_EQ(cmp.status, 0) << cmp.out << cmp.err
                           << "if the change is intended, regenerate with scripts/batch/regen_reference.sh";
  if (cmp.status == 0) fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Shipped, Reference, ::testing::ValuesIn(shipped_scenarios()),
                         [](const auto& info) { return info.param; });

TEST(ReferenceFolder, EveryReferenceHasItsScenario) {
  for (const auto& e : fs::directory_iterator(source_path("tests/reference"))) {
    if (!e.is_directory() || e.path().filename().string().starts_with(".")) continue;
    EXPECT_TRUE(fs::exists(source_path("scenarios/" + e.path().filename().string() + ".yaml")))
        << e.path() << " is a reference without a scenario";
  }
}
