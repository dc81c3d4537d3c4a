#pragma once
// The scenario format described for people and tools, generated from the one declaration of the
// keys (Scenario::fields): `quadmpc schema` prints these.
#include <string>

namespace quadmpc {

/// JSON Schema (draft 2020-12) of a scenario file: types, enums, ranges, no unknown keys, the
/// required keys of list items, descriptions with units and defaults. Constraints that involve
/// several keys (start and goal outside the inflated obstacles, min <= max, conjugate poles) are
/// left to the loader's validation.
std::string scenario_json_schema();

/// The key table of scenarios/README.md (Markdown): key, type, unit, default, constraint, meaning.
std::string scenario_key_table();

}  // namespace quadmpc
