#pragma once
// The vocabulary in which every config struct declares its scenario keys, once.
//
// A config struct (VehicleParams, ControllerConfig, ...) has a static member template
//   template <class Archive, class Self> static void fields(Archive& a, Self& self);
// that names each key with its field, unit, constraint and one-line meaning. Self is the struct
// or the const struct, so the same declaration serves the archives that read (the scenario
// loader) and those that only look (the resolved YAML writer, equality, validation, the JSON
// Schema and the Markdown key table, all in src/scenario/). An archive offers:
//   number(name, double&, meta)            integer(name, int& | std::uint64_t&, meta)
//   text(name, std::string&, meta)         boolean(name, bool&, meta)
//   choice(name, Enum&, meta)              (names from EnumNames<Enum>)
//   numbers(name, std::array<double*, N>, meta), integers(name, std::array<int*, N>, meta)
//   group(name, doc, [&](auto& g) { ... }) (a map of keys declared in place)
//   group(name, Struct&, doc)              (a map of keys declared by Struct::fields)
//   list(name, std::vector<Item>&, meta)   (a list of maps declared by Item::fields, every key
//                                           required in each item unless its meta says optional)
//   poles(name, std::vector<std::complex<double>>&, meta)  (numbers or [re, im] pairs)
#include <array>
#include <cstdint>
#include <string_view>
#include <utility>

namespace quadmpc {

/// A one-field constraint, checked by the scenario validation and documented by the schema.
/// Constraints that involve several fields stay in the validation code.
struct Check {
  enum class Kind {
    kFinite,       ///< any finite number (numbers), any value (integers)
    kPositive,     ///< > 0
    kNonNegative,  ///< >= 0
    kInterval,     ///< lo < x <= hi (left_open) or lo <= x <= hi
    kRange,        ///< integer lo to hi
    kHorizon,      ///< integer 1 to hi steps, 0 or less is an "empty horizon"
  };
  Kind kind = Kind::kFinite;
  double lo = 0.0, hi = 0.0;
  bool left_open = false;

  static constexpr Check finite() { return {}; }
  static constexpr Check positive() { return {Kind::kPositive}; }
  static constexpr Check non_negative() { return {Kind::kNonNegative}; }
  static constexpr Check interval(double lo, double hi, bool left_open) {
    return {Kind::kInterval, lo, hi, left_open};
  }
  static constexpr Check range(long long lo, long long hi) {
    return {Kind::kRange, static_cast<double>(lo), static_cast<double>(hi)};
  }
  static constexpr Check horizon(int hi) { return {Kind::kHorizon, 1.0, static_cast<double>(hi)}; }
};

/// What a key means: its unit ("-" when it has none), constraint and one-line description. For
/// a list, `check` applies to each element. `note` adds to the documented constraint what the
/// validation code checks beyond `check`; `default_note` adds to the documented default.
struct FieldMeta {
  std::string_view unit = "-";
  Check check = {};
  std::string_view doc = "";
  std::string_view note = "";
  std::string_view default_note = "";
  std::size_t max_items = 0;  ///< list(): at most this many items (0: no bound)
  std::size_t items = 0;      ///< poles(): exactly this many entries (0: any)
  bool optional = false;      ///< a key of list() items that an item may leave out (its default stays)
};

/// The scenario names of an enum's values, in the order documented: specialise next to the enum
/// with `static constexpr std::array<std::pair<std::string_view, Enum>, N> kNames`.
template <class Enum>
struct EnumNames;

template <>
struct EnumNames<bool> {
  static constexpr std::array<std::pair<std::string_view, bool>, 2> kNames{{{"true", true}, {"false", false}}};
};

/// The scenario name of `value` (every value of a declared enum has one).
template <class Enum>
constexpr std::string_view enum_name(Enum value) {
  for (const auto& [name, v] : EnumNames<Enum>::kNames)
    if (v == value) return name;
  return "";
}

}  // namespace quadmpc
