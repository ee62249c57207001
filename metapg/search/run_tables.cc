#include "metapg/search/run_tables.h"

#include "metapg/graph/warm_start.h"
#include "metapg/search/algorithm_source.h"
#include "metapg/search/genome.h"
#include "metapg/search/objective_set.h"

namespace metapg {

std::string WarmStartAlgorithmName(std::string_view warm_start) {
  if (warm_start == "sac" || warm_start == "sac_done") return "SAC";
  if (warm_start == "sac_discrete") return "discrete SAC";
  if (warm_start == "dqn") return "DQN";
  if (warm_start == "dqn_clipped") return "DQNClipped";  // Co-Reyes et al.'s names
  if (warm_start == "dqn_reg") return "DQNReg";
  if (warm_start == "ppo" || warm_start == "ppo_continuous") return "PPO";
  if (warm_start == "a2c") return "A2C";
  return std::string(warm_start);
}

std::vector<ScoreRow> RunComparisonRows(const std::vector<ParetoEntry>& entries,
                                        const std::optional<StoredTune>& tuned_sac,
                                        std::string_view warm_start) {
  std::vector<ScoreRow> rows;
  const bool any_front = [&] {
    for (const ParetoEntry& e : entries) {
      if (e.on_front) return true;
    }
    return false;
  }();
  const std::string best_perf = any_front ? BestPerformer(entries).functional_hash : "";
  const std::string best_gen = any_front ? BestGeneralizer(entries).functional_hash : "";
  int point = 0;
  for (const ParetoEntry& e : entries) {  // ordered by validation f_perf
    if (!e.on_front || e.warm_start) continue;
    std::string label = "Pareto " + std::to_string(++point);
    if (e.functional_hash == best_perf) label += ": Best performer";
    if (e.functional_hash == best_gen) {
      label += e.functional_hash == best_perf ? " and best generalizer" : ": Best generalizer";
    }
    // a [genome] run's settings are part of the algorithm: the same graph may be there twice
    const std::string settings = e.settings.empty() ? "" : "; " + GenomeValuesText(e.settings);
    rows.push_back({label + " (" + e.functional_hash.substr(0, 8) + settings + ")", e.validation});
  }
  for (const ParetoEntry& e : entries) {
    if (!e.warm_start) continue;
    std::string label = "warm-start " + WarmStartAlgorithmName(warm_start);
    if (e.on_front) label += " (Pareto-optimal";
    if (e.on_front && e.functional_hash == best_perf) label += ", best performer";
    if (e.on_front && e.functional_hash == best_gen) label += ", best generalizer";
    if (e.on_front) label += ")";
    rows.push_back({label, e.validation});
  }
  if (tuned_sac) {
    // a tune of a graph file or a run's algorithm keeps the paper's label
    const std::string& tuned = tuned_sac->spec.algorithm;
    const std::string name = IsWarmStartName(tuned) ? WarmStartAlgorithmName(tuned) : "SAC";
    rows.push_back({name + " HPT Perf", tuned_sac->result.best_perf_validation});
    rows.push_back({name + " HPT Gen", tuned_sac->result.best_gen_validation});
  }
  return rows;
}

std::string RunComparisonMarkdown(const ExperimentConfig& run_config,
                                  const std::vector<ParetoEntry>& entries,
                                  const std::optional<StoredTune>& tuned_sac) {
  std::string seeds;
  for (uint64_t s : run_config.evolution.validation_seeds) {
    seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  }
  std::string out = ScoreTableMarkdown(
      "Training environment: " + run_config.env + " (preset " + run_config.preset +
          "); mean ± s.e.m. over the validation seeds (" + seeds + ")",
      RunComparisonRows(entries, tuned_sac, run_config.evolution.warm_start),
      /*sample=*/HasSampleObjective(run_config));
  if (tuned_sac) {
    if (tuned_sac->config.env != run_config.env) {
      out += "\nNote: the SAC tune ran on " + tuned_sac->config.env + ", not " + run_config.env +
             ".\n";
    }
    if (tuned_sac->config.evolution.validation_seeds != run_config.evolution.validation_seeds ||
        tuned_sac->config.evolution.seed != run_config.evolution.seed) {
      out += "\nNote: the SAC tune's validation seeds or experiment seed differ from the run's.\n";
    }
    if (!tuned_sac->result.complete) out += "\nNote: the SAC tune has not finished.\n";
  }
  return out;
}

}  // namespace metapg
