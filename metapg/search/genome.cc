#include "metapg/search/genome.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "metapg/core/error.h"
#include "metapg/core/rng.h"
#include "metapg/fitness/training_settings.h"

namespace metapg {

GenomeValues InitialGenomeValues(const ExperimentConfig& config) {
  GenomeValues values;
  for (const SettingAxis& axis : config.genome.axes) {
    values.emplace_back(axis.key, GetSetting(config.training, axis.key));
  }
  return values;
}

std::string GenomeKey(std::string_view functional_hash, const GenomeValues& values) {
  if (values.empty() || functional_hash.empty()) return std::string(functional_hash);
  // length-prefixed, so no two lists of values make the same text
  std::string text;
  for (const auto& [key, value] : values) {
    text += std::to_string(key.size()) + ":" + key + "=" + std::to_string(value.size()) + ":" +
            value + "|";
  }
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "-%08llx",
                static_cast<unsigned long long>(HashString(text) & 0xffffffffull));
  return std::string(functional_hash) + suffix;
}

std::string GenomePayload(std::string_view graph_json, const GenomeValues& values) {
  if (values.empty()) return std::string(graph_json);
  nlohmann::json settings = nlohmann::json::array();
  for (const auto& [key, value] : values) settings.push_back({key, value});
  return nlohmann::json{
      {"kind", "genome"}, {"graph", nlohmann::json::parse(graph_json)}, {"settings", settings}}
      .dump();
}

StoredGenome ParseGenomePayload(std::string_view text, std::string_view what) {
  // a plain graph row is a graph file's JSON, which has no "kind"; the cheap test first
  if (text.find("\"kind\":\"genome\"") == std::string_view::npos) {
    return {std::string(text), {}};
  }
  try {
    const nlohmann::json payload = nlohmann::json::parse(text);
    if (!payload.is_object() || payload.value("kind", "") != "genome") {
      return {std::string(text), {}};
    }
    StoredGenome out;
    out.graph_json = payload.at("graph").dump();
    for (const nlohmann::json& pair : payload.at("settings")) {
      out.values.emplace_back(pair.at(0).get<std::string>(), pair.at(1).get<std::string>());
    }
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string(what) + ": not a genome (graph and settings): " + e.what());
  }
}

ExperimentConfig WithGenomeValues(const ExperimentConfig& config, const GenomeValues& values) {
  ExperimentConfig out = config;
  for (const auto& [key, value] : values) ApplySetting(out.training, key, value);
  return out;
}

std::string GenomeSettingsLines(const GenomeValues& values) {
  std::string out;
  for (const auto& [key, value] : values) out += key + " = " + value + "\n";
  return out;
}

std::string GenomeValuesText(const GenomeValues& values) {
  std::string out;
  for (const auto& [key, value] : values) out += (out.empty() ? "" : " ") + key + "=" + value;
  return out;
}

}  // namespace metapg
