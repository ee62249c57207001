#include "metapg/search/algorithm_source.h"

#include <filesystem>

#include "metapg/core/error.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/functional_hash.h"
#include "metapg/rl/task_inputs.h"
#include "metapg/search/stored_data.h"
#include "metapg/search/tune_output.h"

namespace metapg {
namespace {

namespace fs = std::filesystem;

Algorithm FromGraph(const std::string& name, const Graph& graph) {
  const FunctionalHash hash = ComputeFunctionalHash(graph);
  if (!hash.valid) throw InputError(name + ": the graph is not a usable algorithm: " + hash.reason);
  return {name, GraphToJson(graph), hash.hex()};
}

const ParetoEntry& Best(const std::vector<ParetoEntry>& entries, bool by_gen) {
  const ParetoEntry* best = nullptr;
  for (const ParetoEntry& e : entries) {
    if (!e.on_front) continue;
    const double score = by_gen ? e.validation.gen : e.validation.perf;
    const double best_score = best ? (by_gen ? best->validation.gen : best->validation.perf) : 0;
    if (!best || score > best_score) best = &e;
  }
  if (!best) throw InputError("the run has no Pareto-optimal algorithm");
  return *best;
}

}  // namespace

RunResults ReadRunResults(const std::string& run_dir) {
  const fs::path path = fs::path(run_dir) / "experiment.db";
  if (!fs::exists(path)) throw InputError(path.string() + ": no experiment here");
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(path.string());
  if (IsTuneStore(*store)) throw InputError(run_dir + ": holds a tune, not an evolution run");
  RunResults out;
  out.config = LoadStoredConfig(*store);
  InProcessRunner unused(out.config);
  out.entries = Evolution(out.config, *store, unused).Results();
  if (out.entries.empty()) {
    throw InputError(run_dir +
                     ": meta-validation has not run yet (finish it with metapg evolve "
                     "--resume --out " +
                     run_dir + ")");
  }
  return out;
}

const ParetoEntry& BestPerformer(const std::vector<ParetoEntry>& entries) {
  return Best(entries, false);
}
const ParetoEntry& BestGeneralizer(const std::vector<ParetoEntry>& entries) {
  return Best(entries, true);
}

std::string BaselineAlgorithm(const ExperimentConfig& config) {
  return DefaultWarmStart(TaskGraphInputs(config.env).action_space, config.training.train.trainer);
}

Algorithm ResolveAlgorithm(const std::string& name) {
  // a warm start by name, unpadded (sac, sac_done, and the discrete ones)
  if (IsWarmStartName(name)) return FromGraph(name, WarmStart(name, /*max_size=*/0));
  const size_t at = name.rfind('@');
  if (at != std::string::npos && fs::is_directory(name.substr(0, at))) {
    const std::string dir = name.substr(0, at), member = name.substr(at + 1);
    const RunResults run = ReadRunResults(dir);
    const ParetoEntry* chosen = nullptr;
    if (member == "perf") {
      chosen = &BestPerformer(run.entries);
    } else if (member == "gen") {
      chosen = &BestGeneralizer(run.entries);
    } else {
      for (const ParetoEntry& e : run.entries) {
        if (member.empty() || e.functional_hash.rfind(member, 0) != 0) continue;
        if (chosen) throw InputError(name + ": hash prefix " + member + " matches several");
        chosen = &e;
      }
      if (!chosen) {
        throw InputError(name + ": no meta-validated algorithm of " + dir +
                         " has a hash starting with " + member + " (see metapg show " + dir +
                         " --all; or use @perf or @gen)");
      }
    }
    const std::unique_ptr<ExperimentStore> store =
        ExperimentStore::Open((fs::path(dir) / "experiment.db").string());
    return FromGraph(name, LoadStoredGraph(*store, chosen->graph_id));
  }
  if (!fs::exists(name)) {
    throw InputError(name +
                     ": not an algorithm; expected a warm start (sac, sac_done, sac_discrete, dqn, "
                     "dqn_clipped, dqn_reg), a graph file, or RUN_DIR@HASH, RUN_DIR@perf, "
                     "RUN_DIR@gen");
  }
  return FromGraph(name, LoadGraphFile(name));
}

}  // namespace metapg
