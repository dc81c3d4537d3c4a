#pragma once
// Running the quadmpc binary (and shell recipes) from the batch tests, and reading their tables.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace batch_test {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string out, err;
};

inline fs::path work_dir() {
  return fs::temp_directory_path() / ("quadmpc_batch_" + std::to_string(::getpid()));
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Runs a shell command line, capturing stdout and stderr.
inline Result shell(const std::string& command) {
  fs::create_directories(work_dir());
  const std::string out = (work_dir() / "stdout").string(), err = (work_dir() / "stderr").string();
  const std::string cmd = "(" + command + ") >" + out + " 2>" + err + " </dev/null";
  const int raw = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

/// Runs the quadmpc binary with arguments (a shell word list).
inline Result cli(const std::string& args) { return shell(std::string(QUADMPC_BINARY) + " " + args); }

inline fs::path fresh_dir(const std::string& name) {
  const fs::path p = work_dir() / name;
  fs::remove_all(p);
  return p;
}

inline std::string source_path(const std::string& relative) { return std::string(QUADMPC_SOURCE_DIR) + "/" + relative; }

inline std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

/// sweep.csv with the wall-clock cells (wall_time_s, solve_time_*) blanked. Our tiny sweeps
/// have no quoted cells.
inline std::string without_wall_clock(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line, all;
  std::getline(in, line);
  const auto header = split(line);
  all = line + "\n";
  while (std::getline(in, line)) {
    const auto cells = split(line);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const bool wall = i < header.size() && (header[i] == "wall_time_s" || header[i].starts_with("solve_time_"));
      all += (i ? "," : "") + (wall ? std::string("-") : cells[i]);
    }
    all += "\n";
  }
  return all;
}

/// Rows of a CSV file as cells, header first.
inline std::vector<std::vector<std::string>> rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<std::vector<std::string>> out;
  for (std::string line; std::getline(in, line);) out.push_back(split(line));
  return out;
}

inline int column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

}  // namespace batch_test
