// The one declaration of the keys: the generated key table is the one scenarios/README.md
// carries, and the JSON Schema names exactly the keys the resolved YAML writes.
#include <gtest/gtest.h>

#include <fstream>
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

}  // namespace
}  // namespace quadmpc
