// The one declaration of the keys: the generated key table is the one scenarios/README.md
// carries, and the JSON Schema names exactly the keys the resolved YAML writes.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/scenario/schema.hpp"

namespace quadmpc {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Schema, ScenarioReadmeCarriesTheGeneratedKeyTableVerbatim) {
  const std::string readme = read_text(std::string(QUADMPC_SOURCE_DIR) + "/scenarios/README.md");
  const std::string begin = "<!-- BEGIN quadmpc schema --markdown -->\n";
  const std::string end = "<!-- END quadmpc schema --markdown -->\n";
  const auto b = readme.find(begin), e = readme.find(end);
  ASSERT_NE(b, std::string::npos) << "scenarios/README.md has no BEGIN marker";
  ASSERT_NE(e, std::string::npos) << "scenarios/README.md has no END marker";
  const std::string carried = readme.substr(b + begin.size(), e - b - begin.size());
  EXPECT_EQ(carried, scenario_key_table())
      << "scenarios/README.md's key table differs from `quadmpc schema --markdown`: paste its output "
         "between the markers";
}

/// The dotted leaf paths of a schema's properties (arrays of objects are leaves).
void schema_leaves(const nlohmann::ordered_json& object, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [key, property] : object.at("properties").items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (property.value("type", "") == "object") schema_leaves(property, path, out);
    else out.push_back(path);
  }
}

/// The dotted leaf paths of a resolved YAML document: "key:" lines with nothing after them open
/// a map; list items ("  - {...}") belong to the key above.
std::vector<std::string> yaml_leaves(const std::string& yaml) {
  std::vector<std::string> out, stack;
  std::istringstream in(yaml);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t indent = line.find_first_not_of(' ');
    if (line.compare(indent, 2, "- ") == 0) {  // the key above holds a list: it is a leaf
      if (stack.size() * 2 == indent) {
        std::string path;
        for (const auto& s : stack) path += (path.empty() ? "" : ".") + s;
        out.push_back(path);
        stack.pop_back();
      }
      continue;
    }
    const std::size_t colon = line.find(':');
    stack.resize(indent / 2);
    const std::string key = line.substr(indent, colon - indent);
    std::string path;
    for (const auto& s : stack) path += s + ".";
    if (colon + 1 == line.size()) stack.push_back(key);
    else out.push_back(path + key);
  }
  return out;
}

TEST(Schema, JsonSchemaNamesExactlyTheKeysOfTheResolvedYaml) {
  const auto schema = nlohmann::ordered_json::parse(scenario_json_schema());
  EXPECT_EQ(schema.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
  EXPECT_EQ(schema.at("additionalProperties"), false);
  std::vector<std::string> from_schema;
  schema_leaves(schema, "", from_schema);
  Scenario s = default_scenario();  // with obstacles, so the list is written as items
  EXPECT_EQ(from_schema, yaml_leaves(to_yaml(s)));
  EXPECT_GT(from_schema.size(), 50u);
}

TEST(Schema, ObstacleItemsRequireBothKeysAndTheDefaultsAreTheStructDefaults) {
  const auto schema = nlohmann::ordered_json::parse(scenario_json_schema());
  const auto& obstacles = schema.at("properties").at("obstacles");
  EXPECT_EQ(obstacles.at("items").at("required"), nlohmann::json::array({"center", "radius"}));
  EXPECT_EQ(obstacles.at("maxItems"), 40);
  const auto& p = schema.at("properties");
  const Scenario defaults;
  EXPECT_EQ(p.at("vehicle").at("properties").at("mass").at("default").get<double>(), defaults.vehicle.mass);
  EXPECT_EQ(p.at("vehicle").at("properties").at("mass").at("exclusiveMinimum"), 0);
  EXPECT_EQ(p.at("controller").at("properties").at("stage1").at("properties").at("horizon").at("maximum"), 200);
  EXPECT_EQ(p.at("controller").at("properties").at("solver").at("enum"), nlohmann::json::array({"ipopt", "riccati"}));
  EXPECT_NE(p.at("vehicle").at("properties").at("mass").at("description").get<std::string>().find("[kg]"),
            std::string::npos);
}

/// Out-of-range YAML values of a scalar schema entry (number, integer, enum, boolean): each bound
/// it declares, just past the bound.
std::vector<std::string> bad_values(const nlohmann::ordered_json& p) {
  std::vector<std::string> out;
  if (p.contains("enum")) return {"no_such_value"};
  const std::string type = p.value("type", "");
  if (type == "boolean") return {"3"};
  if (type != "number" && type != "integer") return {};
  const double step = type == "integer" ? 1.0 : 0.5;
  auto text = [](double x) { return nlohmann::json(x).dump(); };
  if (p.contains("exclusiveMinimum")) out.push_back(text(p.at("exclusiveMinimum").get<double>()));
  if (p.contains("minimum")) out.push_back(text(p.at("minimum").get<double>() - step));
  if (p.contains("exclusiveMaximum")) out.push_back(text(p.at("exclusiveMaximum").get<double>()));
  if (p.contains("maximum") && p.at("maximum").get<double>() < 1e18)
    out.push_back(text(p.at("maximum").get<double>() + step));
  return out;
}

/// Every scalar key the schema bounds (and every element of a bounded fixed-length list), set
/// to a value just past each bound in a file: one error at that key's line and column, naming the
/// key, saying what was expected. Keys added later are covered without a new test.
TEST(Schema, EveryBoundedKeyRejectsAValuePastEachBoundAtItsPosition) {
  const auto schema = nlohmann::ordered_json::parse(scenario_json_schema());
  int checked = 0;
  std::function<void(const nlohmann::ordered_json&, const std::vector<std::string>&)> walk =
      [&](const nlohmann::ordered_json& object, const std::vector<std::string>& path) {
        for (const auto& [key, property] : object.at("properties").items()) {
          std::vector<std::string> here = path;
          here.push_back(key);
          if (property.value("type", "") == "object") {
            walk(property, here);
            continue;
          }
          // The key's nested block: "a:\n  b:\n    key: " then the value on the last line.
          std::string yaml, dotted;
          for (std::size_t i = 0; i < here.size(); ++i) {
            yaml += std::string(2 * i, ' ') + here[i] + ":" + (i + 1 < here.size() ? "\n" : " ");
            dotted += (i ? "." : "") + here[i];
          }
          const int line = static_cast<int>(here.size());
          const int column = static_cast<int>(2 * (here.size() - 1) + key.size() + 3);
          auto expect_rejected = [&](const std::string& value, const std::string& key_path, int at_column) {
            SCOPED_TRACE(dotted + ": " + value);
            try {
              load_scenario_string(yaml + value + "\n", "bad.yaml");
              ADD_FAILURE() << "accepted";
            } catch (const InputError& e) {
              EXPECT_EQ(e.line(), line) << e.what();
              EXPECT_EQ(e.column(), at_column) << e.what();
              EXPECT_EQ(e.key_path(), key_path) << e.what();
              EXPECT_NE(e.message().find("expected"), std::string::npos) << e.what();
              ++checked;
            }
          };
          for (const std::string& value : bad_values(property)) expect_rejected(value, dotted, column);
          if (property.contains("prefixItems") && property.contains("default")) {
            // A list of fixed length: each element past its bounds, the others at their default.
            const auto& items = property.at("prefixItems");
            for (std::size_t i = 0; i < items.size(); ++i)
              for (const std::string& value : bad_values(items[i])) {
                std::string list = "[", prefix;
                for (std::size_t j = 0; j < items.size(); ++j) {
                  if (j == i) prefix = list;
                  list += (j == i ? value : property.at("default")[j].dump()) + (j + 1 < items.size() ? ", " : "]");
                }
                expect_rejected(list, dotted + "." + std::to_string(i), column + static_cast<int>(prefix.size()));
              }
          }
        }
      };
  walk(schema, {});
  EXPECT_GT(checked, 60);
}

}  // namespace
}  // namespace quadmpc
