#pragma once

// One trial of `metapg tune`: an algorithm (graph) trained with a configuration of training
// settings on a budget. A tune run is an experiment store of its own whose jobs are trials:
// a job's key (where an evolution store has a functional hash) is TrialKey, and its "graph
// JSON" is the trial's payload, one JSON document with the graph, the settings and the
// budget (docs/STORE.md, "what a job's payload is"). The store treats both as opaque text.

#include <functional>
#include <string>
#include <string_view>

#include "metapg/config/experiment_config.h"
#include "metapg/search/tune_space.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

struct TrialSpec {
  Configuration settings;
  TrialBudget budget;
};

// "trial-" and 32 hex digits of (graph's functional hash, settings, budget): distinct trials
// never share a key, and the same trial always gets the same one (so a resumed tune finds it).
std::string TrialKey(std::string_view graph_hash, const TrialSpec& trial);

// {"kind": "tune_trial", "graph_hash": ..., "graph": {...}, "settings": [[key, value], ...],
//  "budget": {"episodes": E, "seeds": S}}; deterministic text, so one trial is one graph row.
std::string TrialPayload(std::string_view graph_json, std::string_view graph_hash,
                         const TrialSpec& trial);

struct ParsedTrial {
  std::string graph_json;
  std::string graph_hash;
  TrialSpec trial;
};
// An InputError naming `what` when the text is not a trial payload.
ParsedTrial ParseTrialPayload(std::string_view text, std::string_view what);

// The experiment config a trial trains with: the tune's base config with the settings
// applied, `budget.episodes` training episodes and the first `budget.seeds` of S_train.
ExperimentConfig TrialConfig(const ExperimentConfig& base, const TrialSpec& trial);

// A worker's evaluation of a tune job (EvaluateJob for the trial's config and graph).
EvaluationRecord EvaluateTrial(const ExperimentConfig& config, const Job& job,
                               const std::string& payload, int threads = 1,
                               const std::function<void(double)>& on_progress = nullptr);

}  // namespace metapg
