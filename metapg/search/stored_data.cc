#include "metapg/search/stored_data.h"

#include <optional>
#include <string>

#include "metapg/core/error.h"
#include "metapg/graph/graph_file.h"
#include "metapg/store/damaged_store.h"

namespace metapg {

ExperimentConfig LoadStoredConfig(ExperimentStore& store) {
  const std::optional<std::string> text = store.GetMeta("config");
  if (!text) throw InputError(store.path() + ": the store holds no experiment config");
  ExperimentConfig config;
  try {
    config = ParseExperimentConfig(*text, "stored config");
  } catch (const InputError& e) {
    throw DamagedStoreError(store.path(),
                            std::string("its stored config does not parse: ") + e.what());
  }
  // A run stored before these settings existed trained the way they were then, not as
  // today's defaults (ppo_continuous_action.py's head and normalization on continuous tasks):
  // it resumes that way, and a resume with today's config file names the difference.
  const auto absent = [&](const char* key) {
    return text->find("\"" + std::string(key) + "\"") == std::string::npos;
  };
  OnPolicyOptions& on_policy = config.training.train.on_policy;
  if (absent("rollout.policy_head")) on_policy.policy_head = PolicyHead::kTanhGaussian;
  if (absent("rollout.normalize_observations")) on_policy.normalize_observations = false;
  if (absent("rollout.normalize_rewards")) on_policy.normalize_rewards = false;
  return config;
}

namespace {

StoredGenome ReadRow(ExperimentStore& store, int64_t graph_id) {
  try {
    return ParseGenomePayload(store.GraphJson(graph_id), "graph " + std::to_string(graph_id));
  } catch (const InputError& e) {
    throw DamagedStoreError(store.path(), std::string("a stored graph does not load: ") + e.what());
  }
}

}  // namespace

Graph LoadStoredGraph(ExperimentStore& store, int64_t graph_id) {
  const std::string text = ReadRow(store, graph_id).graph_json;
  try {
    return GraphFromJson(text, "graph " + std::to_string(graph_id));
  } catch (const InputError& e) {
    throw DamagedStoreError(store.path(), std::string("a stored graph does not load: ") + e.what());
  }
}

GenomeValues LoadStoredGenomeValues(ExperimentStore& store, int64_t graph_id) {
  return ReadRow(store, graph_id).values;
}

nlohmann::json ParseStoredJson(ExperimentStore& store, const std::string& text,
                               std::string_view what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw DamagedStoreError(store.path(), std::string(what) + " does not parse: " + e.what());
  }
}

}  // namespace metapg
