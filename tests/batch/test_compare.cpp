// quadmpc compare: accepts an identical run, catches a perturbed number and names the first
// divergence, and refuses unusable input with exit status 2.
#include <gtest/gtest.h>

#include "batch/batch_test_util.hpp"

using namespace batch_test;

namespace {

/// One short run, made once for the whole suite.
const fs::path& reference_run() {
  static const fs::path dir = [] {
    const fs::path d = fresh_dir("compare_reference");
    const Result r = cli("run --set duration=1.5 --out " + d.string() + " --quiet");
    EXPECT_EQ(r.status, 0) << r.err;
    return d;
  }();
  return dir;
}

fs::path copy_of_reference(const std::string& name) {
  const fs::path d = fresh_dir(name);
  fs::copy(reference_run(), d, fs::copy_options::recursive);
  return d;
}

/// Rewrites log.csv with cell (row, column) replaced.
void set_cell(const fs::path& dir, int row, const std::string& column_name, const std::string& value) {
  auto t = rows(dir / "log.csv");
  const int c = column(t[0], column_name);
  ASSERT_GE(c, 0) << column_name;
  t[row][c] = value;
  std::string text;
  for (const auto& r : t) {
    for (std::size_t i = 0; i < r.size(); ++i) text += (i ? "," : "") + r[i];
    text += "\n";
  }
  std::ofstream(dir / "log.csv", std::ios::binary) << text;
}

}  // namespace

TEST(Compare, AcceptsAnIdenticalRunAndARerun) {
  const fs::path copy = copy_of_reference("compare_identical");
  const Result r = cli("compare " + copy.string() + " " + reference_run().string());
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("match: 15 rows x"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("solve_time_ms"), std::string::npos) << r.out;  // named as excluded
  // A new run of the same scenario differs only in the wall clock.
  const fs::path again = fresh_dir("compare_rerun");
  ASSERT_EQ(cli("run " + (reference_run() / "scenario.resolved.yaml").string() + " --out " + again.string() + " --quiet").status, 0);
  const Result rerun = cli("compare " + again.string() + " " + reference_run().string() + " --rtol 0 --atol 0");
  EXPECT_EQ(rerun.status, 0) << rerun.out << rerun.err;
}

TEST(Compare, CatchesAPerturbedNumberAndNamesTheFirstDivergence) {
  const fs::path copy = copy_of_reference("compare_perturbed");
  const auto t = rows(reference_run() / "log.csv");
  const double y = std::stod(t[8][column(t[0], "y")]);
  set_cell(copy, 8, "y", std::to_string(y + 1e-4));
  set_cell(copy, 12, "x", "1234");
  const Result r = cli("compare " + copy.string() + " " + reference_run().string());
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("first divergence: t=" + t[8][0] + ", row 8, column y: run="), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("MISMATCH: 2 cells in 2 columns"), std::string::npos) << r.out;
  // Loose enough tolerances (global, or for the two columns) accept it.
  EXPECT_EQ(cli("compare " + copy.string() + " " + reference_run().string() + " --rtol 1e4").status, 0);
  EXPECT_EQ(cli("compare " + copy.string() + " " + reference_run().string() + " --tol y=0:1e-3 --tol x=1e4:0").status, 0);
  EXPECT_EQ(cli("compare " + copy.string() + " " + reference_run().string() + " --tol y=0:1e-3").status, 1);
  // A text cell must be equal.
  const fs::path text = copy_of_reference("compare_text");
  set_cell(text, 3, "input_source", "somethingelse");
  const Result tr = cli("compare " + text.string() + " " + reference_run().string() + " --rtol 1");
  EXPECT_EQ(tr.status, 1);
  EXPECT_NE(tr.out.find("column input_source"), std::string::npos) << tr.out;
}

TEST(Compare, FewerRowsIsAMismatch) {
  const fs::path copy = copy_of_reference("compare_short");
  auto t = rows(copy / "log.csv");
  std::string text;
  for (std::size_t i = 0; i + 3 < t.size(); ++i) {
    for (std::size_t j = 0; j < t[i].size(); ++j) text += (j ? "," : "") + t[i][j];
    text += "\n";
  }
  std::ofstream(copy / "log.csv", std::ios::binary) << text;
  const Result r = cli("compare " + copy.string() + " " + reference_run().string());
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("the run has 12 rows, the reference 15"), std::string::npos) << r.out;
}

TEST(Compare, UnusableInputExitsWithTwo) {
  // A missing folder or file.
  Result r = cli("compare " + (work_dir() / "no_such_run").string() + " " + reference_run().string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("missing file"), std::string::npos) << r.err;
  r = cli("compare " + reference_run().string() + " " + (work_dir() / "no_such_reference").string());
  EXPECT_EQ(r.status, 2);
  // Different columns: one renamed.
  const fs::path renamed = copy_of_reference("compare_columns");
  std::string log = slurp(renamed / "log.csv");
  log.replace(log.find(",vy,"), 4, ",vy2,");
  std::ofstream(renamed / "log.csv", std::ios::binary) << log;
  r = cli("compare " + renamed.string() + " " + reference_run().string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.err.find("different columns"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // A --tol on a column the log does not have, and malformed tolerances.
  EXPECT_EQ(cli("compare " + reference_run().string() + " " + reference_run().string() + " --tol nosuch=0:0").status, 2);
  EXPECT_EQ(cli("compare " + reference_run().string() + " " + reference_run().string() + " --tol x=1").status, 2);
  EXPECT_EQ(cli("compare " + reference_run().string() + " " + reference_run().string() + " --rtol -1").status, 2);
}
