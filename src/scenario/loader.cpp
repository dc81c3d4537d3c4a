// Strict decoding of the Node tree into a Scenario, and the --set overrides.
//
// Each key of the format is a Slot bound to one field of the Scenario being filled: a slot
// decodes a whole YAML value into its field, or (for --set key paths) hands out the slot of one
// sub-key or list element. The same slots serve the file and the overrides, so both get the
// same strictness and the same messages. Every decoded key path records where it was set, so
// the semantic validation afterwards can point at the line that caused a problem.
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>

#include "quadmpc/forest/forest.hpp"
#include "quadmpc/scenario/loader.hpp"
#include "scenario/detail.hpp"

namespace quadmpc {
namespace {

using scenario_detail::describe;
using scenario_detail::Location;
using scenario_detail::Locations;
using scenario_detail::Node;
using scenario_detail::Origin;
using scenario_detail::sanitize;

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// Decoding context: the source of the document being decoded, and the location table.
class Decoder {
 public:
  Decoder(std::string source, Locations& locations)
      : source_(std::move(source)), locations_(locations) {}

  [[noreturn]] void fail(const Node& at, const std::string& path, const std::string& message) const {
    scenario_detail::fail({source_, at.line, at.column}, path, message);
  }

  /// Records that `path` was set at `at`. A value that replaces its whole subtree (a number, a
  /// list) drops the locations recorded below it; a map only merges the keys it names.
  void record(const std::string& path, const Node& at, bool replaces_children) {
    if (replaces_children && !path.empty()) {
      const std::string prefix = path + ".";
      auto it = locations_.lower_bound(prefix);
      while (it != locations_.end() && it->first.compare(0, prefix.size(), prefix) == 0)
        it = locations_.erase(it);
    }
    locations_[path] = Location{source_, at.line, at.column};
  }

 private:
  std::string source_;
  Locations& locations_;
};

// ---- Scalars ---------------------------------------------------------------------------------

bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// YAML 1.2 core schema, decimal integer: [-+]?[0-9]+
bool is_integer_syntax(std::string_view t) {
  std::size_t i = !t.empty() && (t[0] == '-' || t[0] == '+') ? 1 : 0;
  if (i == t.size()) return false;
  for (; i < t.size(); ++i)
    if (!is_digit(t[i])) return false;
  return true;
}

/// YAML 1.2 core schema float: [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?
bool is_float_syntax(std::string_view t) {
  std::size_t i = !t.empty() && (t[0] == '-' || t[0] == '+') ? 1 : 0;
  std::size_t int_digits = 0, frac_digits = 0;
  while (i < t.size() && is_digit(t[i])) ++i, ++int_digits;
  if (i < t.size() && t[i] == '.') {
    ++i;
    while (i < t.size() && is_digit(t[i])) ++i, ++frac_digits;
  }
  if (int_digits == 0 && frac_digits == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
    std::size_t exp_digits = 0;
    while (i < t.size() && is_digit(t[i])) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == t.size();
}

/// YAML 1.2 core schema infinities and NaN.
bool is_non_finite_syntax(std::string_view t) {
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
    t.remove_prefix(1);
    return t == ".inf" || t == ".Inf" || t == ".INF";
  }
  return t == ".inf" || t == ".Inf" || t == ".INF" || t == ".nan" || t == ".NaN" || t == ".NAN";
}

/// For a float whose conversion is out of range: true if it overflows (else it underflows).
bool overflows(std::string_view t) {
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) t.remove_prefix(1);
  const std::size_t e = t.find_first_of("eE");
  const std::string_view mantissa = t.substr(0, e);
  long exponent = 0;
  if (e != std::string_view::npos) {
    std::string_view digits = t.substr(e + 1);
    const bool negative = !digits.empty() && digits[0] == '-';
    if (!digits.empty() && (digits[0] == '-' || digits[0] == '+')) digits.remove_prefix(1);
    for (char c : digits) exponent = std::min<long>(exponent * 10 + (c - '0'), 1000000);
    if (negative) exponent = -exponent;
  }
  // Decimal magnitude of the mantissa: digits before the point from the first non-zero one, or
  // minus the zeros after the point before the first non-zero digit.
  const std::size_t dot = std::min(mantissa.find('.'), mantissa.size());
  const std::size_t first = mantissa.find_first_of("123456789");
  if (first == std::string_view::npos) return false;
  const long magnitude = first < dot ? static_cast<long>(dot - first) : -static_cast<long>(first - dot - 1);
  return magnitude + exponent > 0;
}

double to_double(const Node& node, const std::string& path, const Decoder& d) {
  if (node.kind != Node::Kind::kScalar || node.quoted)
    d.fail(node, path, "wrong type (expected a number, got " + describe(node) + ")");
  std::string_view t = node.text;
  if (is_non_finite_syntax(t))
    d.fail(node, path, "non-finite number (expected a finite number, got " + describe(node) + ")");
  if (!is_float_syntax(t))
    d.fail(node, path, "wrong type (expected a number, got " + describe(node) + ")");
  if (t[0] == '+') t.remove_prefix(1);
  double value = 0.0;
  const auto result = std::from_chars(t.data(), t.data() + t.size(), value);
  if (result.ec == std::errc::result_out_of_range) {
    if (overflows(t))
      d.fail(node, path, "non-finite number (expected a finite number, got " + describe(node) + ")");
    d.fail(node, path,
           "number underflows (expected 0 or a magnitude of at least 4.9406564584124654e-324, got " +
               describe(node) + ")");
  }
  if (result.ec != std::errc() || result.ptr != t.data() + t.size())
    d.fail(node, path, "wrong type (expected a number, got " + describe(node) + ")");
  return value;
}

/// A decimal integer; `what` is "an integer" or "a non-negative integer".
template <class Int>
Int to_integer(const Node& node, const std::string& path, const Decoder& d) {
  const char* expected = std::is_signed_v<Int> ? "an integer" : "a non-negative integer";
  if (node.kind != Node::Kind::kScalar || node.quoted || !is_integer_syntax(node.text))
    d.fail(node, path, std::string("wrong type (expected ") + expected + ", got " + describe(node) + ")");
  std::string_view t = node.text;
  if (t[0] == '+') t.remove_prefix(1);
  if (!std::is_signed_v<Int> && t[0] == '-' && t.find_first_of("123456789") != std::string_view::npos)
    d.fail(node, path, "out of range (expected a non-negative integer, got " + describe(node) + ")");
  if (t[0] == '-' && !std::is_signed_v<Int>) t.remove_prefix(1);  // "-0"
  Int value = 0;
  const auto result = std::from_chars(t.data(), t.data() + t.size(), value);
  if (result.ec == std::errc::result_out_of_range)
    d.fail(node, path,
           "integer out of range (expected at most " +
               std::to_string(std::numeric_limits<Int>::max()) + " in magnitude, got " +
               describe(node) + ")");
  if (result.ec != std::errc() || result.ptr != t.data() + t.size())
    d.fail(node, path, std::string("wrong type (expected ") + expected + ", got " + describe(node) + ")");
  return value;
}

// ---- Slots -----------------------------------------------------------------------------------

class Slot {
 public:
  virtual ~Slot() = default;
  /// Decodes a whole YAML value at `path` into the bound field.
  virtual void decode(const Node& node, const std::string& path, Decoder& d) const = 0;
  /// The slot of sub-key or list index `segment` (a --set key path), found at `where`.
  virtual std::unique_ptr<Slot> child(const std::string& segment, const std::string& path,
                                      const Location& where) const {
    scenario_detail::fail(where, join(path, sanitize(segment)),
                          "unknown key (expected no sub-key: '" + path +
                              "' takes a single value, got '" + sanitize(segment) + "')");
  }
};

using SlotPtr = std::unique_ptr<Slot>;
using MakeSlot = std::function<SlotPtr()>;

class DoubleSlot : public Slot {
 public:
  explicit DoubleSlot(double& value) : value_(value) {}
  void decode(const Node& node, const std::string& path, Decoder& d) const override {
    value_ = to_double(node, path, d);
    d.record(path, node, true);
  }

 private:
  double& value_;
};

template <class Int>
class IntegerSlot : public Slot {
 public:
  explicit IntegerSlot(Int& value) : value_(value) {}
  void decode(const Node& node, const std::string& path, Decoder& d) const override {
    value_ = to_integer<Int>(node, path, d);
    d.record(path, node, true);
  }

 private:
  Int& value_;
};

/// int fields: decoded as 64-bit, then range-checked into int.
class IntSlot : public Slot {
 public:
  explicit IntSlot(int& value) : value_(value) {}
  void decode(const Node& node, const std::string& path, Decoder& d) const override {
    const auto wide = to_integer<std::int64_t>(node, path, d);
    if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max())
      d.fail(node, path,
             "integer out of range (expected at most " + std::to_string(std::numeric_limits<int>::max()) +
                 " in magnitude, got " + describe(node) + ")");
    value_ = static_cast<int>(wide);
    d.record(path, node, true);
  }

 private:
  int& value_;
};

class StringSlot : public Slot {
 public:
  explicit StringSlot(std::string& value) : value_(value) {}
  void decode(const Node& node, const std::string& path, Decoder& d) const override {
    if (node.kind != Node::Kind::kScalar)
      d.fail(node, path, "wrong type (expected a string, got " + describe(node) + ")");
    value_ = node.text;
    d.record(path, node, true);
  }

 private:
  std::string& value_;
};

template <class Enum>
class EnumSlot : public Slot {
 public:
  EnumSlot(Enum& value, std::vector<std::pair<std::string, Enum>> names)
      : value_(value), names_(std::move(names)) {}
  void decode(const Node& node, const std::string& path, Decoder& d) const override {
    std::string expected;
    for (std::size_t i = 0; i < names_.size(); ++i)
      expected += (i == 0 ? "" : i + 1 == names_.size() ? " or " : ", ") + names_[i].first;
    if (node.kind != Node::Kind::kScalar)
      d.fail(node, path, "wrong type (expected " + expected + ", got " + describe(node) + ")");
    for (const auto& [name, value] : names_) {
      if (node.text == name) {
        value_ = value;
        d.record(path, node, true);
        return;
      }
    }
    d.fail(node, path, "unknown value (expected " + expected + ", got " + describe(node) + ")");
  }

 private:
  Enum& value_;
  std::vector<std::pair<std::string, Enum>> names_;
};

/// "0".."size-1" -> index, for --set key paths into lists.
std::size_t parse_index(const std::string& segment, std::size_t size, const std::string& path,
                        const Location& where) {
  const std::string key = join(path, sanitize(segment));
  const std::string range = size == 0 ? "no index: the list is empty" : "an index 0 to " + std::to_string(size - 1);
  bool digits = !segment.empty() && segment.size() <= 9;
  for (char c : segment) digits = digits && is_digit(c);
  if (!digits)
    scenario_detail::fail(where, key, "not a list index (expected " + range + ", got '" + sanitize(segment) + "')");
  const std::size_t index = std::stoul(segment);
  if (index >= size)
    scenario_detail::fail(where, key, "index out of range (expected " + range + ", got " + segment + ")");
  return index;
}

/// A fixed-length list bound to separate variables, each decoded by ElementSlot (DoubleSlot:
/// a Vector3, a centre (cx, cy); IntSlot: forest.count [min, max]). `noun` names the elements
/// in messages ("numbers", "integers").
template <typename T, typename ElementSlot, const char* noun>
class FixedListSlot : public Slot {
 public:
  explicit FixedListSlot(std::vector<T*> values) : values_(std::move(values)) {}
  void decode(const Node& node, const std::string& path, Decoder& d) const override {
    const std::string expected = "a list of " + std::to_string(values_.size()) + " " + noun;
    if (node.kind != Node::Kind::kSequence)
      d.fail(node, path, "wrong type (expected " + expected + ", got " + describe(node) + ")");
    if (node.items.size() != values_.size())
      d.fail(node, path, "wrong length (expected " + expected + ", got " + describe(node) + ")");
    d.record(path, node, true);
    for (std::size_t i = 0; i < values_.size(); ++i)
      ElementSlot(*values_[i]).decode(node.items[i], join(path, std::to_string(i)), d);
  }
  SlotPtr child(const std::string& segment, const std::string& path, const Location& where) const override {
    return std::make_unique<ElementSlot>(*values_[parse_index(segment, values_.size(), path, where)]);
  }

 private:
  std::vector<T*> values_;
};

inline constexpr char kNumbers[] = "numbers";
inline constexpr char kIntegers[] = "integers";
using NumberListSlot = FixedListSlot<double, DoubleSlot, kNumbers>;
using IntListSlot = FixedListSlot<int, IntSlot, kIntegers>;

struct Field {
  std::string name;
  MakeSlot make;
  bool optional = false;  ///< a list item may leave it out (FieldMeta::optional)
};

/// A map of named keys. Decoding merges: keys not named keep their current values, unless
/// `require_all` (an obstacle must state its centre and its radius; optional keys aside).
class MapSlot : public Slot {
 public:
  explicit MapSlot(std::vector<Field> fields, bool require_all = false)
      : fields_(std::move(fields)), require_all_(require_all) {}

  void decode(const Node& node, const std::string& path, Decoder& d) const override {
    if (node.kind != Node::Kind::kMap)
      d.fail(node, path, "wrong type (expected a map, got " + describe(node) + ")");
    d.record(path, node, false);
    std::vector<const Node*> seen(fields_.size(), nullptr);
    for (const auto& [key, value] : node.entries) {
      if (key.kind != Node::Kind::kScalar)
        d.fail(key, path, "key is not a string (expected a key name, got " + describe(key) + ")");
      const std::size_t index = find(key.text);
      if (index == fields_.size()) d.fail(key, join(path, sanitize(key.text)), unknown_key(key.text));
      const std::string key_path = join(path, key.text);
      if (seen[index] != nullptr)
        d.fail(key, key_path,
               "duplicate key (expected each key once, got a second '" + key.text +
                   "'; the first is at line " + std::to_string(seen[index]->line) + ", column " +
                   std::to_string(seen[index]->column) + ")");
      seen[index] = &key;
      fields_[index].make()->decode(value, key_path, d);
    }
    if (require_all_) {
      for (std::size_t i = 0; i < fields_.size(); ++i)
        if (seen[i] == nullptr && !fields_[i].optional)
          d.fail(node, join(path, fields_[i].name),
                 "missing key (expected keys " + names(true) + ", got no '" + fields_[i].name + "')");
    }
  }

  SlotPtr child(const std::string& segment, const std::string& path, const Location& where) const override {
    const std::size_t index = find(segment);
    if (index == fields_.size())
      scenario_detail::fail(where, join(path, sanitize(segment)), unknown_key(segment));
    return fields_[index].make();
  }

 private:
  std::size_t find(const std::string& key) const {
    for (std::size_t i = 0; i < fields_.size(); ++i)
      if (fields_[i].name == key) return i;
    return fields_.size();
  }

  /// The key names; `mark_optional`: the optional ones as "velocity (optional)".
  std::string names(bool mark_optional = false) const {
    std::string s;
    for (std::size_t i = 0; i < fields_.size(); ++i)
      s += (i == 0 ? "" : ", ") + fields_[i].name + (mark_optional && fields_[i].optional ? " (optional)" : "");
    return s;
  }

  std::string unknown_key(const std::string& key) const {
    std::size_t best = 0;
    int best_distance = std::numeric_limits<int>::max();
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      const int distance = scenario_detail::edit_distance(key, fields_[i].name);
      if (distance < best_distance) best = i, best_distance = distance;
    }
    return "unknown key (expected one of " + names() + "; did you mean '" + fields_[best].name + "'?)";
  }

  std::vector<Field> fields_;
  bool require_all_;
};

/// A list of maps whose keys Item::fields declares (obstacles: {center: [x, y], radius: r});
/// every key is required in each item, and the whole list is replaced.
template <class Item>
class MapListSlot : public Slot {
 public:
  explicit MapListSlot(std::vector<Item>& items) : items_(items) {}
  void decode(const Node& node, const std::string& path, Decoder& d) const override {
    if (node.kind != Node::Kind::kSequence)
      d.fail(node, path, "wrong type (expected a list of maps with keys " + key_names() + ", got " + describe(node) + ")");
    d.record(path, node, true);
    std::vector<Item> items(node.items.size());
    for (std::size_t i = 0; i < node.items.size(); ++i)
      item_slot(items[i], true)->decode(node.items[i], join(path, std::to_string(i)), d);
    items_ = std::move(items);
  }
  SlotPtr child(const std::string& segment, const std::string& path, const Location& where) const override {
    return item_slot(items_[parse_index(segment, items_.size(), path, where)], false);
  }

 private:
  static SlotPtr item_slot(Item& item, bool require_all);
  static std::string key_names();
  std::vector<Item>& items_;
};

/// One eigenvalue: a number (real) or [re, im].
class EigenvalueSlot : public Slot {
 public:
  explicit EigenvalueSlot(std::complex<double>& value) : value_(value) {}
  void decode(const Node& node, const std::string& path, Decoder& d) const override {
    if (node.kind == Node::Kind::kSequence) {
      if (node.items.size() != 2)
        d.fail(node, path, "wrong length (expected a number or a [re, im] list, got " + describe(node) + ")");
      parts().decode(node, path, d);
    } else if (node.kind == Node::Kind::kScalar) {
      if (node.quoted || !(is_float_syntax(node.text) || is_non_finite_syntax(node.text)))
        d.fail(node, path, "wrong type (expected a number or a [re, im] list, got " + describe(node) + ")");
      value_ = {to_double(node, path, d), 0.0};
      d.record(path, node, true);
    } else {
      d.fail(node, path, "wrong type (expected a number or a [re, im] list, got " + describe(node) + ")");
    }
  }
  SlotPtr child(const std::string& segment, const std::string& path, const Location& where) const override {
    return parts().child(segment, path, where);
  }

 private:
  NumberListSlot parts() const {
    // std::complex<double> is layout-compatible with double[2] ([complex.numbers.general]).
    auto* re_im = reinterpret_cast<double*>(&value_);
    return NumberListSlot({re_im, re_im + 1});
  }
  std::complex<double>& value_;
};

/// observer.eigenvalues: the whole list is replaced; the count is checked by the validation.
class EigenvalueListSlot : public Slot {
 public:
  explicit EigenvalueListSlot(std::vector<std::complex<double>>& values) : values_(values) {}
  void decode(const Node& node, const std::string& path, Decoder& d) const override {
    if (node.kind != Node::Kind::kSequence)
      d.fail(node, path,
             "wrong type (expected a list of " + std::to_string(kAugmented) + " eigenvalues, got " +
                 describe(node) + ")");
    d.record(path, node, true);
    std::vector<std::complex<double>> values(node.items.size());
    for (std::size_t i = 0; i < node.items.size(); ++i)
      EigenvalueSlot(values[i]).decode(node.items[i], join(path, std::to_string(i)), d);
    values_ = std::move(values);
  }
  SlotPtr child(const std::string& segment, const std::string& path, const Location& where) const override {
    return std::make_unique<EigenvalueSlot>(values_[parse_index(segment, values_.size(), path, where)]);
  }

 private:
  std::vector<std::complex<double>>& values_;
};

// ---- The schema ------------------------------------------------------------------------------
// The slots are built from the one declaration of the keys (the `fields` of each config struct,
// common/fields.hpp), eagerly: each map's slots are bound to the fields of the struct being filled.

class SlotBuilder {
 public:
  std::vector<Field> fields;

  void number(std::string_view name, double& v, const FieldMeta& m) {
    add(name, [&v] { return std::make_unique<DoubleSlot>(v); }, m.optional);
  }
  void integer(std::string_view name, int& v, const FieldMeta&) {
    add(name, [&v] { return std::make_unique<IntSlot>(v); });
  }
  void integer(std::string_view name, std::uint64_t& v, const FieldMeta&) {
    add(name, [&v] { return std::make_unique<IntegerSlot<std::uint64_t>>(v); });
  }
  void text(std::string_view name, std::string& v, const FieldMeta&) {
    add(name, [&v] { return std::make_unique<StringSlot>(v); });
  }
  template <class Enum>
  void choice(std::string_view name, Enum& v, const FieldMeta&) {
    std::vector<std::pair<std::string, Enum>> names;
    for (const auto& [text, value] : EnumNames<Enum>::kNames) names.emplace_back(std::string(text), value);
    add(name, [&v, names] { return std::make_unique<EnumSlot<Enum>>(v, names); });
  }
  template <std::size_t N>
  void numbers(std::string_view name, std::array<double*, N> v, const FieldMeta& m) {
    add(name, [v] { return std::make_unique<NumberListSlot>(std::vector<double*>(v.begin(), v.end())); }, m.optional);
  }
  template <std::size_t N>
  void integers(std::string_view name, std::array<int*, N> v, const FieldMeta&) {
    add(name, [v] { return std::make_unique<IntListSlot>(std::vector<int*>(v.begin(), v.end())); });
  }
  void poles(std::string_view name, std::vector<std::complex<double>>& v, const FieldMeta&) {
    add(name, [&v] { return std::make_unique<EigenvalueListSlot>(v); });
  }
  template <class Item>
  void list(std::string_view name, std::vector<Item>& v, const FieldMeta&) {
    add(name, [&v] { return std::make_unique<MapListSlot<Item>>(v); });
  }
  template <class Declare>
  void group(std::string_view name, std::string_view, Declare&& declare) {
    SlotBuilder children;
    declare(children);
    add(name, [fields = std::move(children.fields)] { return std::make_unique<MapSlot>(fields); });
  }
  template <class Struct>
  void group(std::string_view name, Struct& value, std::string_view doc) {
    group(name, doc, [&value](SlotBuilder& g) { Struct::fields(g, value); });
  }

 private:
  void add(std::string_view name, MakeSlot make, bool optional = false) {
    fields.push_back({std::string(name), std::move(make), optional});
  }
};

template <class Item>
SlotPtr MapListSlot<Item>::item_slot(Item& item, bool require_all) {
  SlotBuilder b;
  Item::fields(b, item);
  return std::make_unique<MapSlot>(std::move(b.fields), require_all);
}

template <class Item>
std::string MapListSlot<Item>::key_names() {
  Item item;
  SlotBuilder b;
  Item::fields(b, item);
  std::string names;
  for (std::size_t i = 0; i < b.fields.size(); ++i)
    names += (i == 0 ? "" : i + 1 == b.fields.size() ? " and " : ", ") + b.fields[i].name +
             (b.fields[i].optional ? " (optional)" : "");
  return names;
}

SlotPtr root_slot(Scenario& s) {
  SlotBuilder b;
  Scenario::fields(b, s);
  return std::make_unique<MapSlot>(std::move(b.fields));
}

// ---- Overrides -------------------------------------------------------------------------------

/// Applies one "key.path=value" (the `index`-th override, 0-based) to `s`.
void apply_override(Scenario& s, const std::string& argument, std::size_t index, Locations& locations) {
  const std::string kSource = "--set";
  const int line = static_cast<int>(index) + 1;
  auto at = [&](std::size_t offset) { return Location{kSource, line, static_cast<int>(offset) + 1}; };
  scenario_detail::check_text(argument, Origin{kSource, line, 0});

  const std::size_t equals = argument.find('=');
  if (equals == std::string::npos)
    scenario_detail::fail(at(0), "", "malformed override (expected key.path=value, got '" + sanitize(argument) + "')");
  const std::string key = argument.substr(0, equals);
  if (key.empty())
    scenario_detail::fail(at(0), "", "missing key path (expected key.path=value, got '" + sanitize(argument) + "')");

  SlotPtr slot = root_slot(s);
  std::string path;
  for (std::size_t start = 0;;) {
    const std::size_t dot = key.find('.', start);
    const std::string segment = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (segment.empty())
      scenario_detail::fail(at(start), path,
                            "empty key in key path (expected key.path=value, got '" + sanitize(key) + "')");
    slot = slot->child(segment, path, at(start));
    path = join(path, segment);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }

  const Node value = scenario_detail::parse_document(
      argument.substr(equals + 1), Origin{kSource, line, static_cast<int>(equals) + 1}, true);
  Decoder decoder(kSource, locations);
  slot->decode(value, path, decoder);
}

/// forest.enabled: replaces obstacles, start, goal and wind by the forest drawn from the seed,
/// then disables the forest, so to_yaml writes the expanded scenario (which reloads to the same
/// one). The generated keys are located at forest.enabled, for the validation's messages.
void expand_forest(Scenario& s, const std::string& source, Locations& locations) {
  scenario_detail::validate_forest_located(s, source, locations);
  const auto enabled = locations.find("forest.enabled");
  const Location at = enabled != locations.end() ? enabled->second : Location{source, 0, 0};
  const forest::ForestLayout f =
      forest::generate_forest(s.forest, s.seed, obstacles::inflation(s.vehicle.radius, s.controller.obstacle_margin));
  if (!f.complete())
    scenario_detail::fail(
        locations.count("forest.count") ? locations.at("forest.count") : at, "forest.count",
        "forest too dense (expected room for " + std::to_string(f.requested_count) +
            " cylinders with the forest's spacing, corridor and clearances, got " +
            std::to_string(f.obstacles.size()) + " placed after " +
            std::to_string(forest::kAttemptsPerCylinder) + " draws for the next; seed " +
            std::to_string(s.seed) + ")");
  s.obstacles = f.obstacles;
  s.start_position = f.start_W;
  s.goal_position = f.goal_W;
  s.wind.acceleration = f.wind_W;
  s.forest.enabled = false;
  for (const char* key : {"obstacles", "start.position", "goal.position", "wind.acceleration"}) {
    const std::string prefix = std::string(key) + ".";
    for (auto it = locations.lower_bound(prefix);
         it != locations.end() && it->first.compare(0, prefix.size(), prefix) == 0;)
      it = locations.erase(it);
    locations[key] = at;
  }
}

/// plant.vehicle.*: each key the scenario leaves unset (in the file and by --set) is the model's,
/// from vehicle.*, so by default the plant flies the vehicle the controller is designed for.
void inherit_plant_vehicle(Scenario& s, const Locations& locations) {
  const auto unset = [&](const std::string& key) { return locations.count("plant.vehicle." + key) == 0; };
  VehicleParams& plant = s.plant.vehicle;
  if (unset("mass")) plant.mass = s.vehicle.mass;
  if (unset("arm_length")) plant.arm_length = s.vehicle.arm_length;
  for (int i = 0; i < 3; ++i)
    if (unset("inertia." + std::to_string(i))) plant.inertia[i] = s.vehicle.inertia[i];
  if (unset("yaw_moment_coefficient")) plant.yaw_moment_coefficient = s.vehicle.yaw_moment_coefficient;
  plant.radius = s.vehicle.radius;  // not a plant key: clearance uses vehicle.radius
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, 0, 0, "", "cannot read scenario (expected a file, got a directory)");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path, 0, 0, "",
                     std::string("cannot open scenario (expected a readable file, got: ") + std::strerror(errno) + ")");
  // Read at most one byte past the limit: check_text then reports "too large" without reading
  // a huge file whole.
  std::string text(scenario_detail::kMaxInputBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > scenario_detail::kMaxInputBytes) {
    const auto size = std::filesystem::file_size(path, ec);
    throw InputError(path, 1, 1, "",
                     "input too large (expected at most " + std::to_string(scenario_detail::kMaxInputBytes) +
                         " bytes, got " + (ec ? std::string("more") : std::to_string(size)) + ")");
  }
  if (in.bad()) throw InputError(path, 0, 0, "", "cannot read scenario (expected a readable file, got a read error)");
  return text;
}

}  // namespace

Scenario load_scenario_string(const std::string& yaml_text, const std::string& source_name,
                              const std::vector<std::string>& overrides) {
  return load_scenario_string(yaml_text, source_name, overrides, nullptr);
}

Scenario load_scenario_string(const std::string& yaml_text, const std::string& source_name,
                              const std::vector<std::string>& overrides, KeyLocations* key_locations) {
  Locations locations;
  Scenario scenario;
  const Node root = scenario_detail::parse_document(yaml_text, Origin{source_name, 0, 0}, false);
  Decoder decoder(source_name, locations);
  if (root.kind != Node::Kind::kMap)
    decoder.fail(root, "", "top level is not a map (expected a mapping of keys, got " + describe(root) + ")");
  root_slot(scenario)->decode(root, "", decoder);
  for (std::size_t i = 0; i < overrides.size(); ++i) apply_override(scenario, overrides[i], i, locations);
  inherit_plant_vehicle(scenario, locations);
  if (scenario.forest.enabled) expand_forest(scenario, source_name, locations);
  scenario_detail::validate_located(scenario, source_name, locations);
  if (key_locations) {
    std::map<std::string, KeyLocation> entries;
    for (const auto& [key, at] : locations) entries[key] = KeyLocation{at.source, at.line, at.column};
    *key_locations = KeyLocations(source_name, std::move(entries));
  }
  return scenario;
}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides) {
  return load_scenario_file(path, overrides, nullptr);
}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides,
                            KeyLocations* locations) {
  return load_scenario_string(read_file(path), path, overrides, locations);
}

KeyLocation KeyLocations::locate(std::string key_path) const {
  // The key itself, else a key below it that was set (controller.weights.input for
  // controller.weights), else its nearest recorded ancestor.
  if (!key_path.empty()) {
    const std::string prefix = key_path + ".";
    if (auto it = entries_.lower_bound(prefix); it != entries_.end() && it->first.compare(0, prefix.size(), prefix) == 0 &&
                                                 !entries_.count(key_path))
      return it->second;
  }
  for (;;) {
    if (auto it = entries_.find(key_path); it != entries_.end()) return it->second;
    if (key_path.empty()) return {source_, 0, 0};
    const std::size_t dot = key_path.rfind('.');
    key_path = dot == std::string::npos ? "" : key_path.substr(0, dot);
  }
}

InputError KeyLocations::error(const std::string& key_path, const std::string& message) const {
  const KeyLocation at = locate(key_path);
  return InputError(at.source, at.line, at.column, key_path, message);
}

}  // namespace quadmpc
