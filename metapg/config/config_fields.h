#pragma once

// The one table of experiment-file fields: [experiment] and [workers] are declared here, each
// field once, with its type, its check and its one-line description; [training] reuses
// TrainingSettings() of the fitness module, whose keys carry no type, so each key's type is
// found once by probing ApplySetting (a key that takes "true" is a boolean, "1,2" a list, ...).
// The parser, ResolvedConfigToml and docs/CONFIG.md all read these tables.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace metapg {

struct ExperimentConfig;

enum class FieldType { kInteger, kFloat, kBoolean, kString, kIntegerList, kStringList };

// "an integer", "a number", ... for messages.
std::string_view ExpectedText(FieldType type);
std::string_view TypeName(FieldType type);  // "integer", "float", ... for the docs

using FieldValue = std::variant<int64_t, double, bool, std::string, std::vector<int64_t>,
                                std::vector<std::string>>;

struct ConfigField {
  std::string_view section;  // "experiment" or "workers"
  std::string_view key;
  FieldType type;
  std::string_view description;
  std::function<FieldValue(const ExperimentConfig&)> get;
  // `value` has the field's type and passed `check`.
  std::function<void(ExperimentConfig&, const FieldValue&)> set;
  // Empty when the value is acceptable, else the one-line reason ("expected an integer >= 2").
  std::function<std::string(const FieldValue&)> check;
};

// [experiment] then [workers], in file order.
const std::vector<ConfigField>& ConfigFields();

// The type of a TrainingSettings() key; InternalError for unknown keys.
FieldType TrainingSettingType(std::string_view key);

// A value as a TOML literal: 64, 0.5, 3600.0, true, "sac", [1000, 1001], ["perf", "gen"].
std::string TomlLiteral(const FieldValue& value);

// A training setting's text (GetSetting's "64,64") as a TOML literal of the key's type.
std::string TrainingTomlLiteral(std::string_view key, const std::string& text);

// The markdown tables of every field with its type, default and description, as
// docs/CONFIG.md embeds them (a test keeps the two equal).
std::string ConfigFieldsMarkdown();

}  // namespace metapg
