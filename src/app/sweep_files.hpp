#pragma once
// What the sweep and the merge of sweeps both read: numbers in run ids, sweep descriptions
// (sweep.json). Private to src/app.
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "quadmpc/common/error.hpp"
#include "quadmpc/io/files.hpp"

namespace quadmpc::app {

/// The "format" of sweep.json.
inline constexpr const char* kFormat = "quadmpc sweep 1";

/// A decimal unsigned integer that is the whole of `s`, else nothing.
inline std::optional<std::uint64_t> parse_u64(std::string_view s) {
  std::uint64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

/// The first field of two sweep descriptions that differs ("" if none), ignoring `ignored`.
inline std::string first_difference(const nlohmann::json& a, const nlohmann::json& b,
                             const std::set<std::string>& ignored) {
  std::set<std::string> keys;
  for (const auto& [k, v] : a.items()) keys.insert(k);
  for (const auto& [k, v] : b.items()) keys.insert(k);
  for (const auto& k : keys) {
    if (ignored.count(k)) continue;
    if (!a.contains(k) || !b.contains(k) || a[k] != b[k]) return k;
  }
  return "";
}

inline nlohmann::json read_json(const std::filesystem::path& p) {
  try {
    return nlohmann::json::parse(io::read_file(p));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(p.string(), 0, 0, "", std::string("unreadable JSON (") + e.what() + ")");
  } catch (const std::runtime_error&) {
    throw InputError(p.string(), 0, 0, "", "cannot read file");
  }
}

}  // namespace quadmpc::app
