// The hostile corpus (tests/hostile/NNN-*.yaml, written by make_corpus.py): every file is bad
// input, so `quadmpc run FILE --out DIR` must exit 2 with exactly one `file:line:column: ` line on
// stderr, nothing on stdout, no DIR, and nothing written anywhere (the run's working directory,
// a fresh temporary folder, is compared before and after). Also the fuzzer's findings
// (tests/hostile/fuzz/, from scripts/fuzz.sh) replayed through the fuzz target's entry point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace fs = std::filesystem;

namespace {

const fs::path kCorpus = fs::path(QUADMPC_SOURCE_DIR) / "tests" / "hostile";
constexpr std::size_t kMinCorpusSize = 200;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<fs::path> files(const fs::path& dir, bool numbered) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file()) continue;
    if (numbered && !(name.size() > 4 && std::isdigit(static_cast<unsigned char>(name[0])) &&
                      name.ends_with(".yaml")))
      continue;
    out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Every path below `dir` with its size, as text (the "nothing written" check).
std::string listing(const fs::path& dir) {
  std::set<std::string> entries;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    entries.insert(fs::relative(e.path(), dir).string() + (e.is_regular_file() ? " " + std::to_string(e.file_size()) : "/"));
  std::string out;
  for (const auto& e : entries) out += e + "\n";
  return out;
}

class HostileCorpus : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("quadmpc_hostile_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "capture");
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(HostileCorpus, EveryFileIsRejectedWithOneLineAndWritesNothing) {
  const auto corpus = files(kCorpus, true);
  ASSERT_GE(corpus.size(), kMinCorpusSize) << "run tests/hostile/make_corpus.py";
  const std::regex kErrorLine("^[^:]+:[0-9]+:[0-9]+: [^\n]*\n$");
  int checked = 0;
  for (const fs::path& file : corpus) {
    SCOPED_TRACE(file.filename().string());
    const fs::path cwd = root_ / ("cwd-" + std::to_string(checked));
    fs::create_directories(cwd);
    const fs::path out = cwd / "out";
    const fs::path stdout_path = root_ / "capture" / "stdout", stderr_path = root_ / "capture" / "stderr";
    const std::string before = listing(cwd);
    const std::string cmd = "cd '" + cwd.string() + "' && exec '" + std::string(QUADMPC_BINARY) + "' run '" +
                            file.string() + "' --out '" + out.string() + "' >'" + stdout_path.string() + "' 2>'" +
                            stderr_path.string() + "' </dev/null";
    const int raw = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(raw)) << "killed by a signal: " << (WIFSIGNALED(raw) ? WTERMSIG(raw) : -1);
    const std::string err = read_bytes(stderr_path);
    EXPECT_EQ(WEXITSTATUS(raw), 2) << err;
    EXPECT_TRUE(std::regex_match(err, kErrorLine)) << "stderr: " << err.substr(0, 2000);
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err.substr(0, 2000);
    EXPECT_EQ(read_bytes(stdout_path), "");
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(listing(cwd), before);
    fs::remove_all(cwd);
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(corpus.size()));
  // Nothing appeared beside the working folders either.
  EXPECT_EQ(listing(root_), "capture/\ncapture/stderr " + std::to_string(fs::file_size(root_ / "capture" / "stderr")) +
                                "\ncapture/stdout 0\n");
}

// Each fuzzer finding, fed to the fuzz target's entry point (which aborts on a finding).
TEST(HostileFuzz, FindingsReplayCleanly) {
  const auto findings = files(kCorpus / "fuzz", false);
  for (const fs::path& file : findings) {
    SCOPED_TRACE(file.filename().string());
    const std::string data = read_bytes(file);
    EXPECT_EQ(LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()), 0);
  }
  // The corpus files too: the loader alone, with and without overrides (NUL splits them).
  for (const fs::path& file : files(kCorpus, true)) {
    const std::string data = read_bytes(file).substr(0, 1 << 16);
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
  }
}

}  // namespace
