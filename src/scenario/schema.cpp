// `quadmpc schema`: the JSON Schema and the Markdown key table, walking the declaration.
#include "quadmpc/scenario/schema.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "scenario/detail.hpp"

namespace quadmpc {
namespace {

using Json = nlohmann::ordered_json;
using scenario_detail::format_double;

std::string with_unit(const FieldMeta& m) {
  std::string d(m.doc);
  if (m.unit != "-") d += " [" + std::string(m.unit) + "]";
  if (!m.note.empty()) d += " (" + std::string(m.note) + ")";
  return d;
}

/// The JSON Schema keywords of a one-field constraint on a number or an integer.
void add_check(Json& j, const Check& c) {
  switch (c.kind) {
    case Check::Kind::kPositive: j["exclusiveMinimum"] = 0; break;
    case Check::Kind::kNonNegative: j["minimum"] = 0; break;
    case Check::Kind::kInterval:
      j[c.left_open ? "exclusiveMinimum" : "minimum"] = c.lo;
      j["maximum"] = c.hi;
      break;
    case Check::Kind::kRange:
    case Check::Kind::kHorizon:
      j["minimum"] = static_cast<long long>(c.lo);
      j["maximum"] = static_cast<long long>(c.hi);
      break;
    case Check::Kind::kFinite: break;
  }
}

Json fixed_array(const Json& item, std::size_t n) {
  Json j{{"type", "array"}};
  j["prefixItems"] = Json::array();
  for (std::size_t i = 0; i < n; ++i) j["prefixItems"].push_back(item);
  j["items"] = false;
  j["minItems"] = n;
  j["maxItems"] = n;
  return j;
}

/// Builds the "properties" of one object schema.
class JsonSchemaWriter {
 public:
  Json properties = Json::object();
  std::vector<std::string> names;
  std::vector<std::string> required;  ///< names without FieldMeta::optional

  void number(std::string_view name, const double& v, const FieldMeta& m) {
    Json j{{"type", "number"}};
    add_check(j, m.check);
    put(name, j, m, v);
  }
  template <class Int>
  void integer(std::string_view name, const Int& v, const FieldMeta& m) {
    Json j{{"type", "integer"}};
    if constexpr (std::is_same_v<Int, std::uint64_t>) {
      j["minimum"] = 0;
      j["maximum"] = std::numeric_limits<std::uint64_t>::max();
    }
    add_check(j, m.check);
    put(name, j, m, v);
  }
  void text(std::string_view name, const std::string& v, const FieldMeta& m) {
    put(name, Json{{"type", "string"}, {"minLength", 1}}, m, v);
  }
  template <class Enum>
  void choice(std::string_view name, const Enum& v, const FieldMeta& m) {
    if constexpr (std::is_same_v<Enum, bool>) {
      put(name, Json{{"type", "boolean"}}, m, v);
    } else {
      Json j{{"enum", Json::array()}};
      for (const auto& [text, value] : EnumNames<Enum>::kNames) j["enum"].push_back(std::string(text));
      put(name, j, m, std::string(enum_name(v)));
    }
  }
  template <class T, std::size_t N>
  void numbers(std::string_view name, const std::array<T*, N>& v, const FieldMeta& m) { list_of("number", name, v, m); }
  template <class T, std::size_t N>
  void integers(std::string_view name, const std::array<T*, N>& v, const FieldMeta& m) { list_of("integer", name, v, m); }
  void poles(std::string_view name, const std::vector<std::complex<double>>& v, const FieldMeta& m) {
    // A real pole strictly inside the unit circle, or a [re, im] pair (its modulus is checked by
    // the loader).
    Json real{{"type", "number"}, {"exclusiveMinimum", -1}, {"exclusiveMaximum", 1}};
    Json pair = fixed_array(Json{{"type", "number"}, {"exclusiveMinimum", -1}, {"exclusiveMaximum", 1}}, 2);
    Json j{{"type", "array"}, {"items", Json{{"oneOf", Json::array({real, pair})}}}};
    if (m.items != 0) j["minItems"] = m.items, j["maxItems"] = m.items;
    Json d = Json::array();
    for (const auto& z : v) d.push_back(z.imag() == 0.0 ? Json(z.real()) : Json::array({z.real(), z.imag()}));
    put(name, j, m, d);
  }
  template <class Item>
  void list(std::string_view name, const std::vector<Item>& items, const FieldMeta& m) {
    const Item item{};
    JsonSchemaWriter w;
    Item::fields(w, item);
    Json object = w.object_schema("");
    for (auto& [key, property] : object["properties"].items())
      if (std::find(w.required.begin(), w.required.end(), key) != w.required.end()) property.erase("default");
    object["required"] = w.required;
    Json j{{"type", "array"}, {"items", object}};
    if (m.max_items != 0) j["maxItems"] = m.max_items;
    put(name, j, m, Json::array());
  }
  template <class Declare>
  void group(std::string_view name, std::string_view doc, Declare&& declare) {
    JsonSchemaWriter w;
    declare(w);
    names.emplace_back(name);
    properties[std::string(name)] = w.object_schema(doc);
  }
  template <class Struct>
  void group(std::string_view name, const Struct& value, std::string_view doc) {
    group(name, doc, [&value](JsonSchemaWriter& g) { Struct::fields(g, value); });
  }

  Json object_schema(std::string_view doc) const {
    Json j{{"type", "object"}};
    if (!doc.empty()) j["description"] = std::string(doc);
    j["properties"] = properties;
    j["additionalProperties"] = false;
    return j;
  }

 private:
  /// A fixed-length list of `type` ("number", "integer"), the check on each element.
  template <class T, std::size_t N>
  void list_of(const char* type, std::string_view name, const std::array<T*, N>& v, const FieldMeta& m) {
    Json item{{"type", type}};
    add_check(item, m.check);
    Json d = Json::array();
    for (T* x : v) d.push_back(*x);
    put(name, fixed_array(item, N), m, d);
  }
  template <class Default>
  void put(std::string_view name, Json j, const FieldMeta& m, const Default& value) {
    j["description"] = with_unit(m);
    j["default"] = value;
    names.emplace_back(name);
    if (!m.optional) required.emplace_back(name);
    properties[std::string(name)] = std::move(j);
  }
};

/// The constraint column: the one-field check, then what the validation adds.
std::string constraint_text(const FieldMeta& m, bool is_list, bool numeric = true) {
  std::string c;
  const Check& k = m.check;
  switch (k.kind) {
    case Check::Kind::kPositive: c = "> 0"; break;
    case Check::Kind::kNonNegative: c = ">= 0"; break;
    case Check::Kind::kInterval:
      c = "in " + std::string(k.left_open ? "(" : "[") + format_double(k.lo) + ", " + format_double(k.hi) + "]";
      break;
    case Check::Kind::kRange:
      c = std::to_string(static_cast<long long>(k.lo)) + " to " + std::to_string(static_cast<long long>(k.hi));
      break;
    case Check::Kind::kHorizon:
      c = "1 to " + std::to_string(static_cast<long long>(k.hi)) + " (0 or less: \"empty horizon\")";
      break;
    case Check::Kind::kFinite: c = numeric ? "finite" : ""; break;
  }
  if (is_list && !c.empty()) c = "each " + c;
  if (!m.note.empty()) c += (c.empty() ? "" : "; ") + std::string(m.note);
  return c;
}

/// One table row per key (groups add their name to the path, lists and their items are one row).
class MarkdownWriter {
 public:
  MarkdownWriter(std::string& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}

  void number(std::string_view name, const double& v, const FieldMeta& m) {
    row(name, "number", format_double(v), m, false);
  }
  void integer(std::string_view name, const int& v, const FieldMeta& m) {
    row(name, "integer", std::to_string(v), m, false);
  }
  void integer(std::string_view name, const std::uint64_t& v, const FieldMeta& m) {
    row(name, "integer (uint64)", std::to_string(v), m, false,
        "0 to " + std::to_string(std::numeric_limits<std::uint64_t>::max()), false);
  }
  void text(std::string_view name, const std::string& v, const FieldMeta& m) {
    row(name, "string", v, m, false, "", false);
  }
  template <class Enum>
  void choice(std::string_view name, const Enum& v, const FieldMeta& m) {
    std::string type;
    const auto& names = EnumNames<Enum>::kNames;
    for (std::size_t i = 0; i < names.size(); ++i)
      type += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + ("`" + std::string(names[i].first) + "`");
    row(name, type, std::string(enum_name(v)), m, false, "", false);
  }
  template <class T, std::size_t N>
  void numbers(std::string_view name, const std::array<T*, N>& v, const FieldMeta& m) {
    row(name, "list of " + std::to_string(N) + " numbers", scenario_detail::flow_list(v), m, true);
  }
  template <class T, std::size_t N>
  void integers(std::string_view name, const std::array<T*, N>& v, const FieldMeta& m) {
    row(name, "list of " + std::to_string(N) + " integers", scenario_detail::flow_list(v), m, true);
  }
  void poles(std::string_view name, const std::vector<std::complex<double>>& v, const FieldMeta& m) {
    const std::string count = m.items != 0 ? std::to_string(m.items) + " " : "";
    row(name, "list of " + count + "entries", scenario_detail::poles_text(v), m, false,
        m.items != 0 ? "exactly " + std::to_string(m.items) : "", false);
  }
  template <class Item>
  void list(std::string_view name, const std::vector<Item>& items, const FieldMeta& m) {
    const Item item{};
    std::string shape, checks;
    ItemShape s{shape, checks};
    Item::fields(s, item);
    std::string constraint = m.max_items != 0 ? "at most " + std::to_string(m.max_items) : "";
    if (!m.note.empty()) constraint += (constraint.empty() ? "" : " ") + std::string(m.note);
    if (!checks.empty()) constraint += (constraint.empty() ? "" : "; ") + checks;
    FieldMeta listed = m;
    listed.check = Check::finite();
    listed.note = "";
    row(name, "list of `{" + shape + "}`", items.empty() ? "[]" : "...", listed, false, constraint, false);
  }
  template <class Declare>
  void group(std::string_view name, std::string_view, Declare&& declare) {
    MarkdownWriter children(out_, path(name));
    declare(children);
  }
  template <class Struct>
  void group(std::string_view name, const Struct& value, std::string_view doc) {
    group(name, doc, [&value](MarkdownWriter& g) { Struct::fields(g, value); });
  }

 private:
  /// The keys of a list item as `center: [x, y], radius: r`-like text, and their checks.
  struct ItemShape {
    std::string& shape;
    std::string& checks;
    void add(std::string_view name, const std::string& what, const FieldMeta& m, bool is_list) {
      shape += (shape.empty() ? "" : ", ") + std::string(name) + (m.optional ? " (optional)" : "") + ": " + what;
      const std::string c = constraint_text(m, is_list);
      if (!c.empty()) checks += (checks.empty() ? "" : "; ") + ("`" + std::string(name) + "` " + c);
    }
    void number(std::string_view name, const double&, const FieldMeta& m) { add(name, "number", m, false); }
    template <class T, std::size_t N>
    void numbers(std::string_view name, const std::array<T*, N>&, const FieldMeta& m) {
      add(name, "[" + std::to_string(N) + " numbers]", m, true);
    }
  };

  std::string path(std::string_view name) const {
    return prefix_.empty() ? std::string(name) : prefix_ + "." + std::string(name);
  }
  void row(std::string_view name, const std::string& type, const std::string& default_value, const FieldMeta& m,
           bool is_list, const std::string& bound = "", bool numeric = true) {
    std::string constraint = constraint_text(m, is_list, numeric);
    if (!bound.empty()) constraint = bound + (constraint.empty() ? "" : "; " + constraint);
    std::string dflt = "`" + default_value + "`";
    if (!m.default_note.empty()) dflt += " " + std::string(m.default_note);
    out_ += "| `" + path(name) + "` | " + type + " | " + std::string(m.unit) + " | " + dflt + " | " + constraint +
            " | " + std::string(m.doc) + " |\n";
  }
  std::string& out_;
  std::string prefix_;
};

}  // namespace

std::string scenario_json_schema() {
  const Scenario defaults;
  JsonSchemaWriter w;
  Scenario::fields(w, defaults);
  Json schema{{"$schema", "https://json-schema.org/draft/2020-12/schema"},
              {"title", "quadmpc scenario"},
              {"description",
               "A quadmpc scenario file (YAML). Every key is optional; a missing key keeps its default. "
               "Checks that involve several keys are made by the loader."}};
  const Json object = w.object_schema("");
  for (const auto& [key, value] : object.items()) schema[key] = value;
  return schema.dump(2) + "\n";
}

std::string scenario_key_table() {
  const Scenario defaults;
  std::string out =
      "| key | type | unit | default | constraint | meaning |\n"
      "|---|---|---|---|---|---|\n";
  MarkdownWriter w(out, "");
  Scenario::fields(w, defaults);
  return out;
}

}  // namespace quadmpc
