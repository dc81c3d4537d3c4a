#pragma once
// Internals of the scenario loader shared by its .cpp files (not installed, not public).
#include <array>
#include <complex>
#include <map>
#include <type_traits>
#include <string>
#include <utility>
#include <vector>

#include "quadmpc/common/error.hpp"
#include "quadmpc/scenario/scenario.hpp"

namespace quadmpc::scenario_detail {

inline constexpr int kMaxNestingDepth = 64;               ///< maps + lists nested in a document
inline constexpr std::size_t kMaxInputBytes = 1u << 20;   ///< 1 MiB: a scenario is a few kB

/// Where a document's text comes from, and how yaml-cpp's 0-based marks map to what we report.
/// A file: line = mark.line + 1, column = mark.column + 1. A --set value: line = the override's
/// 1-based index, column = column_offset + mark.column + 1 (the value is one line).
struct Origin {
  std::string source;
  int fixed_line = 0;     ///< 0 for a file
  int column_offset = 0;  ///< bytes before the text within its line (the "key.path=" part)
};

/// A position in some source, 1-based (0 = unknown).
struct Location {
  std::string source;
  int line = 0;
  int column = 0;
};

/// Where each key path ("controller.weights.input", "obstacles.2.center.0") was last set.
using Locations = std::map<std::string, Location>;

struct MapEntry;

/// A YAML node as written: kinds, scalars as text, entries in document order (duplicates kept,
/// so the loader can reject them), and positions.
struct Node {
  enum class Kind { kNull, kScalar, kSequence, kMap };
  Kind kind = Kind::kNull;
  bool quoted = false;  ///< scalar was written '...' or "..." (so it is a string, never a number)
  std::string text;     ///< scalar value
  int line = 0, column = 0;
  std::vector<Node> items;                      ///< sequence items
  std::vector<MapEntry> entries;                ///< map entries (key, value)
};

/// One key: value pair of a map. A struct rather than std::pair<Node, Node>: a pair of an
/// incomplete type inside Node does not compile with clang and libstdc++ 12.
struct MapEntry {
  MapEntry(Node k, Node v) : key(std::move(k)), value(std::move(v)) {}
  Node key;
  Node value;
};

[[noreturn]] void fail(const Location& where, const std::string& key_path,
                       const std::string& message);

/// Rejects text yaml-cpp should never see: NUL bytes, invalid UTF-8, control characters.
void check_text(const std::string& text, const Origin& origin);

/// Parses exactly one YAML document. With `allow_empty`, no document gives a null node at the
/// start of the text; without it, "empty scenario" is an error.
Node parse_document(const std::string& text, const Origin& origin, bool allow_empty);

/// "null", "a map", "a list of 2", "'abc'" (plain scalar), "the string \"abc\"" (quoted).
std::string describe(const Node& node);

/// Printable, single-line, at most ~40 characters.
std::string sanitize(const std::string& text);

/// Shortest text that reads back to the same double (std::to_chars), e.g. "0.1", "1e-05".
std::string format_double(double value);

/// A double-quoted YAML string (bytes >= 0x80 pass through: the text is UTF-8).
std::string quoted(const std::string& text);

/// "[a, b, c]": the flow list of a fixed-length list of numbers or integers.
template <class T, std::size_t N>
std::string flow_list(const std::array<T*, N>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < N; ++i) {
    out += i == 0 ? "" : ", ";
    if constexpr (std::is_floating_point_v<std::remove_const_t<T>>) out += format_double(*values[i]);
    else out += std::to_string(*values[i]);
  }
  return out + "]";
}

/// Eigenvalues as the loader reads them: a flow list of numbers (real) and [re, im] pairs.
std::string poles_text(const std::vector<std::complex<double>>& poles);

/// Edit distance (optimal string alignment, case-insensitive), for "did you mean".
int edit_distance(const std::string& a, const std::string& b);

/// Semantic validation of the forest.* keys alone (the loader runs it before expanding a forest).
void validate_forest_located(const Scenario& scenario, const std::string& source,
                             const Locations& locations);

/// Semantic validation; errors are placed at the recorded location of the offending key (or its
/// nearest recorded ancestor), else at `source`:0:0.
void validate_located(const Scenario& scenario, const std::string& source,
                      const Locations& locations);

}  // namespace quadmpc::scenario_detail
