#pragma once

// Naming the algorithm `metapg tune` and `metapg transfer` work on: "sac" (the warm start),
// "sac_done" (SAC for a task that can terminate), the discrete warm starts ("sac_discrete",
// "dqn", "dqn_clipped", "dqn_reg"), a graph file, or a member of a finished evolution
// run's meta-validated set, as RUN_DIR@HASH_PREFIX, RUN_DIR@perf (its best performer: the
// Pareto-optimal algorithm with the highest stability-adjusted validation f_perf) or RUN_DIR@gen
// (the best generalizer).

#include <string>
#include <vector>

#include "metapg/config/experiment_config.h"
#include "metapg/search/evolution.h"

namespace metapg {

struct Algorithm {
  std::string name;  // as given
  std::string graph_json;
  std::string graph_hash;
};

// An InputError naming `name` when it is none of the above, the graph is invalid, or the
// run has not been meta-validated, or a hash prefix matches no member or several.
Algorithm ResolveAlgorithm(const std::string& name);

// The warm start a tune of the config's task tunes without --algorithm, and transfer's tuned
// baseline: "sac" on a continuous task (the paper's), "sac_discrete" on a discrete one, and on
// train.family = on_policy "ppo" (discrete) or "ppo_continuous".
std::string BaselineAlgorithm(const ExperimentConfig& config);

// A finished run's meta-validated algorithms (Evolution::Results) and its config.
struct RunResults {
  ExperimentConfig config;
  std::vector<ParetoEntry> entries;
};
RunResults ReadRunResults(const std::string& run_dir);

// Among the Pareto-optimal entries; `entries` must hold one.
const ParetoEntry& BestPerformer(const std::vector<ParetoEntry>& entries);
const ParetoEntry& BestGeneralizer(const std::vector<ParetoEntry>& entries);

}  // namespace metapg
