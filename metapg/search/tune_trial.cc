#include "metapg/search/tune_trial.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "metapg/core/error.h"
#include "metapg/core/rng.h"
#include "metapg/fitness/training_settings.h"
#include "metapg/search/evaluate_job.h"

namespace metapg {
namespace {

std::string Hex16(uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

}  // namespace

std::string TrialKey(std::string_view graph_hash, const TrialSpec& trial) {
  // a length-prefixed text of every part, so no two trials make the same text
  std::string text = std::to_string(graph_hash.size()) + ":" + std::string(graph_hash);
  for (const auto& [key, value] : trial.settings) {
    text += "|" + std::to_string(key.size()) + ":" + key + "=" + std::to_string(value.size()) +
            ":" + value;
  }
  text += "|episodes=" + std::to_string(trial.budget.episodes) +
          "|seeds=" + std::to_string(trial.budget.seeds);
  return "trial-" + Hex16(HashString(text)) + Hex16(HashString("second half|" + text));
}

std::string TrialPayload(std::string_view graph_json, std::string_view graph_hash,
                         const TrialSpec& trial) {
  nlohmann::json settings = nlohmann::json::array();
  for (const auto& [key, value] : trial.settings) settings.push_back({key, value});
  const nlohmann::json payload = {
      {"kind", "tune_trial"},
      {"graph_hash", graph_hash},
      {"graph", nlohmann::json::parse(graph_json)},
      {"settings", settings},
      {"budget", {{"episodes", trial.budget.episodes}, {"seeds", trial.budget.seeds}}}};
  return payload.dump();
}

ParsedTrial ParseTrialPayload(std::string_view text, std::string_view what) {
  try {
    const nlohmann::json payload = nlohmann::json::parse(text);
    if (payload.at("kind") != "tune_trial") {
      throw InputError(std::string(what) + ": not a tune trial (kind " + payload.at("kind").dump() +
                       ")");
    }
    ParsedTrial parsed;
    parsed.graph_json = payload.at("graph").dump();
    parsed.graph_hash = payload.at("graph_hash").get<std::string>();
    for (const nlohmann::json& pair : payload.at("settings")) {
      parsed.trial.settings.emplace_back(pair.at(0).get<std::string>(),
                                         pair.at(1).get<std::string>());
    }
    parsed.trial.budget.episodes = payload.at("budget").at("episodes").get<int>();
    parsed.trial.budget.seeds = payload.at("budget").at("seeds").get<int>();
    return parsed;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string(what) + ": not a tune trial: " + e.what());
  }
}

ExperimentConfig TrialConfig(const ExperimentConfig& base, const TrialSpec& trial) {
  ExperimentConfig config = base;
  for (const auto& [key, value] : trial.settings) ApplySetting(config.training, key, value);
  if (trial.budget.episodes < 1 || trial.budget.seeds < 1 ||
      trial.budget.seeds > static_cast<int>(config.training.seeds.size())) {
    throw InputError("a trial's budget (" + std::to_string(trial.budget.episodes) + " episodes, " +
                     std::to_string(trial.budget.seeds) +
                     " seeds) does not fit the tune's training seeds");
  }
  config.training.train.training_episodes = trial.budget.episodes;
  config.training.seeds.resize(trial.budget.seeds);
  return config;
}

EvaluationRecord EvaluateTrial(const ExperimentConfig& config, const Job& job,
                               const std::string& payload, int threads,
                               const std::function<void(double)>& on_progress) {
  const ParsedTrial parsed = ParseTrialPayload(payload, "job " + std::to_string(job.id));
  return EvaluateJob(TrialConfig(config, parsed.trial), job, parsed.graph_json, threads,
                     on_progress);
}

}  // namespace metapg
