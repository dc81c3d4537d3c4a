// quadmpc merge: the shards of one sweep joined into the sweep.csv the unsharded sweep gives.
#include <algorithm>
#include <map>

#include "app/csv.hpp"
#include "app/sweep_files.hpp"
#include "quadmpc/app/sweep.hpp"

namespace fs = std::filesystem;

namespace quadmpc::app {

MergeResult merge_sweeps(const std::vector<fs::path>& dirs, const fs::path& out) {
  if (dirs.empty()) throw InputError("merge", 0, 0, "", "no shard folders given");
  struct ShardOutput {
    fs::path dir;
    nlohmann::json description;
    std::vector<std::string> lines;
  };
  std::vector<ShardOutput> shards;
  for (const auto& d : dirs) {
    ShardOutput s;
    s.dir = d;
    if (!fs::exists(d / "sweep.json"))
      throw InputError(d.string(), 0, 0, "", "not a sweep output folder (no sweep.json)");
    s.description = read_json(d / "sweep.json");
    if (s.description.value("format", "") != kFormat || !s.description.contains("shard") || s.description["shard"].is_null())
      throw InputError((d / "sweep.json").string(), 0, 0, "", "not a shard's sweep.json (expected format '" +
                                                                   std::string(kFormat) + "' with a shard)");
    if (!fs::exists(d / "sweep.csv"))
      throw InputError(d.string(), 0, 0, "", "no sweep.csv: this shard has not finished (run its sweep command again)");
    s.lines = csv::lines(io::read_file(d / "sweep.csv"));
    if (s.lines.empty()) throw InputError((d / "sweep.csv").string(), 0, 0, "", "empty file");
    shards.push_back(std::move(s));
  }
  for (const auto& s : shards)
    if (fs::exists(out) && fs::exists(s.dir) && fs::equivalent(out, s.dir))
      throw InputError(out.string(), 0, 0, "", "the merged output must not be one of the shard folders");

  const auto& first = shards.front();
  const int n = first.description["shard"].value("n", 0);
  std::map<int, const ShardOutput*> by_k;
  for (const auto& s : shards) {
    const std::string diff = first_difference(first.description, s.description, {"scenario", "shard"});
    if (!diff.empty())
      throw InputError((s.dir / "sweep.json").string(), 0, 0, diff,
                       "not a shard of the same sweep as " + first.dir.string());
    const int k = s.description["shard"].value("k", 0), sn = s.description["shard"].value("n", 0);
    if (sn != n)
      throw InputError((s.dir / "sweep.json").string(), 0, 0, "shard",
                       "shard " + std::to_string(k) + "/" + std::to_string(sn) + " of a split into " +
                           std::to_string(sn) + " (expected " + std::to_string(n) + " as in " + first.dir.string() + ")");
    if (s.lines.front() != first.lines.front())
      throw InputError((s.dir / "sweep.csv").string(), 1, 1, "", "header differs from " + (first.dir / "sweep.csv").string());
    const auto [it, fresh] = by_k.emplace(k, &s);
    if (!fresh)
      throw InputError(s.dir.string(), 0, 0, "shard",
                       "shard " + std::to_string(k) + "/" + std::to_string(n) + " given twice (also " + it->second->dir.string() + ")");
  }
  for (int k = 1; k <= n; ++k)
    if (!by_k.count(k))
      throw InputError("merge", 0, 0, "shard", "shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing");

  const std::size_t total = first.description.value("runs", std::size_t{0});
  std::vector<std::string> rows(total);
  std::vector<bool> seen(total, false);
  MergeResult result;
  for (const auto& s : shards) {
    const int k = s.description["shard"].value("k", 0);
    for (std::size_t i = 1; i < s.lines.size(); ++i) {
      const auto cells = csv::split_line(s.lines[i]);
      const std::uint64_t index = cells.size() > 1 ? parse_u64(cells[1]).value_or(total) : total;
      const fs::path where = s.dir / "sweep.csv";
      const int line = static_cast<int>(i) + 1;
      if (index >= total)
        throw InputError(where.string(), line, 0, "index", "not a run index of this sweep (expected 0 to " + std::to_string(total - 1) + ")");
      if (static_cast<int>(index % n) != k - 1)
        throw InputError(where.string(), line, 0, "index", "run " + std::to_string(index) + " does not belong to shard " + std::to_string(k) + "/" + std::to_string(n));
      if (seen[index]) throw InputError(where.string(), line, 0, "index", "run " + std::to_string(index) + " appears twice");
      seen[index] = true;
      rows[index] = s.lines[i];
    }
  }
  for (std::size_t i = 0; i < total; ++i)
    if (!seen[i]) throw InputError("merge", 0, 0, "index", "run " + std::to_string(i) + " is in no shard's sweep.csv");

  const auto header = csv::split_line(first.lines.front());
  const auto status_col = std::find(header.begin(), header.end(), "status") - header.begin();
  std::string text = first.lines.front() + "\n";
  for (const auto& r : rows) {
    text += r + "\n";
    const auto cells = csv::split_line(r);
    if (static_cast<std::size_t>(status_col) < cells.size() && cells[status_col] != "ok") ++result.failed;
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(out.string(), 0, 0, "", "cannot create the output folder (" + ec.message() + ")");
  if (fs::exists(out / "sweep.json") && !read_json(out / "sweep.json").contains("merged_from"))
    throw InputError(out.string(), 0, 0, "", "holds a sweep's own output (expected an empty or merged folder)");
  nlohmann::json merged = first.description;
  merged["shard"] = nullptr;
  nlohmann::json from = nlohmann::json::array();
  for (int k = 1; k <= n; ++k) from.push_back(by_k[k]->dir.string());
  merged["merged_from"] = from;
  io::write_file_atomic(out / "sweep.json", merged.dump(2) + "\n");
  result.csv = out / "sweep.csv";
  io::write_file_atomic(result.csv, text);
  result.rows = static_cast<int>(total);
  result.shards = n;
  return result;
}

}  // namespace quadmpc::app
