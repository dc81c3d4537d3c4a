// Scenario -> YAML (every key, in the loader's format) and exact equality, both walking the one
// declaration of the keys (Scenario::fields).
#include <algorithm>
#include <variant>

#include "quadmpc/scenario/loader.hpp"
#include "scenario/detail.hpp"

namespace quadmpc {
namespace scenario_detail {

std::string quoted(const std::string& text) {
  static const char* kHex = "0123456789abcdef";
  std::string out = "\"";
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') out += {'\\', ch};
    else if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) out += {'\\', 'x', kHex[c >> 4], kHex[c & 15]};
    else out += ch;
  }
  return out + "\"";
}

std::string poles_text(const std::vector<std::complex<double>>& poles) {
  std::string out = "[";
  for (std::size_t i = 0; i < poles.size(); ++i) {
    const std::complex<double> z = poles[i];
    out += i == 0 ? "" : ", ";
    out += z.imag() == 0.0 ? format_double(z.real())
                           : "[" + format_double(z.real()) + ", " + format_double(z.imag()) + "]";
  }
  return out + "]";
}

}  // namespace scenario_detail

namespace {

using scenario_detail::flow_list;
using scenario_detail::format_double;

/// Writes each key as `name: value` in block style (groups indented by two), or, inside a list
/// item, as a flow map's `name: value, name: value`.
class YamlWriter {
 public:
  YamlWriter(std::string& out, int indent, bool flow = false) : out_(out), indent_(indent), flow_(flow) {}

  void number(std::string_view name, const double& v, const FieldMeta&) { leaf(name, format_double(v)); }
  void integer(std::string_view name, const int& v, const FieldMeta&) { leaf(name, std::to_string(v)); }
  void integer(std::string_view name, const std::uint64_t& v, const FieldMeta&) { leaf(name, std::to_string(v)); }
  void text(std::string_view name, const std::string& v, const FieldMeta&) { leaf(name, scenario_detail::quoted(v)); }
  template <class Enum>
  void choice(std::string_view name, const Enum& v, const FieldMeta&) { leaf(name, std::string(enum_name(v))); }
  template <class T, std::size_t N>
  void numbers(std::string_view name, const std::array<T*, N>& v, const FieldMeta& m) {
    // An optional list-item key at zero (a cylinder that stands still) is left out, so the
    // resolved YAML of scenarios that do not use it reads as before.
    if (m.optional && std::all_of(v.begin(), v.end(), [](const T* x) { return *x == T{}; })) return;
    leaf(name, flow_list(v));
  }
  template <class T, std::size_t N>
  void integers(std::string_view name, const std::array<T*, N>& v, const FieldMeta&) { leaf(name, flow_list(v)); }
  void poles(std::string_view name, const std::vector<std::complex<double>>& v, const FieldMeta&) {
    leaf(name, scenario_detail::poles_text(v));
  }
  template <class Item>
  void list(std::string_view name, const std::vector<Item>& items, const FieldMeta&) {
    if (items.empty()) return leaf(name, "[]");
    out_ += pad() + std::string(name) + ":\n";
    for (const Item& item : items) {
      out_ += pad() + "  - {";
      YamlWriter flow(out_, 0, true);
      Item::fields(flow, item);
      out_ += "}\n";
    }
  }
  template <class Declare>
  void group(std::string_view name, std::string_view, Declare&& declare) {
    out_ += pad() + std::string(name) + ":\n";
    YamlWriter children(out_, indent_ + 2);
    declare(children);
  }
  template <class Struct>
  void group(std::string_view name, const Struct& value, std::string_view doc) {
    group(name, doc, [&value](YamlWriter& g) { Struct::fields(g, value); });
  }

 private:
  std::string pad() const { return std::string(static_cast<std::size_t>(indent_), ' '); }
  void leaf(std::string_view name, const std::string& value) {
    if (flow_) {
      out_ += (first_ ? "" : ", ") + std::string(name) + ": " + value;
      first_ = false;
    } else {
      out_ += pad() + std::string(name) + ": " + value + "\n";
    }
  }
  std::string& out_;
  int indent_;
  bool flow_;
  bool first_ = true;
};

/// Every value of a scenario, in declaration order, as a flat list (list sizes included), so two
/// scenarios are equal exactly when their lists are: doubles compare with == (so -0 == 0 and
/// NaN != NaN, as field-by-field comparison would).
class Flattener {
 public:
  using Leaf = std::variant<double, long long, std::uint64_t, std::string>;
  std::vector<Leaf> leaves;

  void number(std::string_view, const double& v, const FieldMeta&) { leaves.emplace_back(v); }
  void integer(std::string_view, const int& v, const FieldMeta&) { leaves.emplace_back(static_cast<long long>(v)); }
  void integer(std::string_view, const std::uint64_t& v, const FieldMeta&) { leaves.emplace_back(v); }
  void text(std::string_view, const std::string& v, const FieldMeta&) { leaves.emplace_back(v); }
  template <class Enum>
  void choice(std::string_view, const Enum& v, const FieldMeta&) { leaves.emplace_back(static_cast<long long>(v)); }
  template <class T, std::size_t N>
  void numbers(std::string_view, const std::array<T*, N>& v, const FieldMeta&) {
    for (T* x : v) leaves.emplace_back(static_cast<double>(*x));
  }
  template <class T, std::size_t N>
  void integers(std::string_view, const std::array<T*, N>& v, const FieldMeta&) {
    for (T* x : v) leaves.emplace_back(static_cast<long long>(*x));
  }
  void poles(std::string_view, const std::vector<std::complex<double>>& v, const FieldMeta&) {
    leaves.emplace_back(static_cast<long long>(v.size()));
    for (const auto& z : v) leaves.emplace_back(z.real()), leaves.emplace_back(z.imag());
  }
  template <class Item>
  void list(std::string_view, const std::vector<Item>& items, const FieldMeta&) {
    leaves.emplace_back(static_cast<long long>(items.size()));
    for (const Item& item : items) Item::fields(*this, item);
  }
  template <class Declare>
  void group(std::string_view, std::string_view, Declare&& declare) { declare(*this); }
  template <class Struct>
  void group(std::string_view, const Struct& value, std::string_view) { Struct::fields(*this, value); }
};

std::vector<Flattener::Leaf> flatten(const Scenario& s) {
  Flattener f;
  Scenario::fields(f, s);
  return std::move(f.leaves);
}

}  // namespace

std::string to_yaml(const Scenario& s) {
  std::string y = "# quadmpc scenario, fully resolved (every key; units and meaning in scenarios/README.md).\n";
  YamlWriter writer(y, 0);
  Scenario::fields(writer, s);
  return y;
}

bool operator==(const Scenario& a, const Scenario& b) { return flatten(a) == flatten(b); }

}  // namespace quadmpc
