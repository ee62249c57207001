#pragma once

// The paper's Table 1/4-6 for one evolution run (`metapg show DIR --tables`): every
// Pareto-optimal algorithm (by validation f_perf, the best performer and best generalizer
// named), the warm start, and, when a tune of SAC is given, its best-performance and
// best-generalizability configurations; f_perf and f_gen as mean ± s.e.m. over the
// validation seeds.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "metapg/search/comparison_table.h"
#include "metapg/search/evolution.h"
#include "metapg/search/tune_output.h"

namespace metapg {

// The algorithm a warm start is, as the tables name it: "SAC" for the paper's SAC (and for
// sac_done, SAC with terminations), "discrete SAC", "DQN", "DQNClipped", "DQNReg", "PPO"
// (ppo, ppo_continuous), "A2C"; any other name as given.
std::string WarmStartAlgorithmName(std::string_view warm_start);

// `warm_start` is the run's (experiment.warm_start): its row is "warm-start SAC" for SAC runs,
// as in the paper's tables, "warm-start DQN" for a DQN run, and so on. The tune's rows are
// named by the algorithm it tuned where that is a warm start ("SAC HPT Perf", "DQN HPT
// Perf"), "SAC HPT" otherwise.
std::vector<ScoreRow> RunComparisonRows(const std::vector<ParetoEntry>& entries,
                                        const std::optional<StoredTune>& tuned_sac,
                                        std::string_view warm_start);

// Markdown with a title naming the environment (an f_sample column on a run whose objectives
// include it), and a note when the tune's validation seeds
// or experiment seed differ from the run's (its numbers then do not compare like for like).
std::string RunComparisonMarkdown(const ExperimentConfig& run_config,
                                  const std::vector<ParetoEntry>& entries,
                                  const std::optional<StoredTune>& tuned_sac);

}  // namespace metapg
