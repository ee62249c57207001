#pragma once

// What the report shows, read from an experiment store alone (finished or still running):
// the validated Pareto set, the search generation by generation, and for the front's
// algorithms and the warm start their per-seed scores, per-configuration returns and
// per-episode training series (from the evaluation's result JSON, fitness/result_json.h).
// A result written before a field existed simply lacks that part (no training curves, say).

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "metapg/config/experiment_config.h"
#include "metapg/graph/graph.h"
#include "metapg/moo/objectives.h"
#include "metapg/report/blend_curve.h"
#include "metapg/search/evolution.h"
#include "metapg/search/genome.h"
#include "metapg/search/tune_output.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

struct SeedRow {
  uint64_t seed = 0;
  std::string status, reason;
  double perf = 0, gen = 0;
};

// Mean evaluation return (over seeds and episodes; faulted episodes left out) on one
// configuration: the training one (sweep "train") or one value of a swept parameter.
struct ConfigReturn {
  std::string sweep, param;  // param is empty for the training configuration
  double value = 0;
  double mean_return = 0;
  int episodes = 0;       // returns averaged
  bool training = false;  // the value is the training configuration's
};

struct EpisodePoint {
  int64_t env_steps = 0;
  double episode_return = 0, policy_entropy = 0, policy_grad_norm = 0;
};

struct SeedSeries {
  uint64_t seed = 0;
  std::vector<EpisodePoint> episodes;
};

// What an evaluation's result JSON says per seed; `training_values` gives, per swept
// parameter, its value in the training configuration (to mark it).
struct ResultDetails {
  std::vector<SeedRow> seeds;
  std::vector<ConfigReturn> configs;
  std::vector<SeedSeries> series;  // empty when the result records no episodes
};
ResultDetails ReadResultDetails(const nlohmann::json& result,
                                const std::map<std::string, double>& training_values);

// A front member (or the warm start) with everything its card shows.
struct AlgorithmData {
  int64_t graph_id = 0;
  std::string hash;
  std::string label;  // "warm start", "front 1", ...
  bool warm_start = false;
  Graph graph;
  GenomeValues settings;  // its [genome] training settings (search/genome.h); empty without
  std::optional<EvaluationRecord> train, validation;
  std::string details_phase;  // the phase `details` come from: "validate" when validated
  ResultDetails details;
};

// One generation of a repeat: its parents' training fitness and first front, and what making
// and evaluating its children cost.
struct GenerationData {
  int repeat = 0, generation = 0;
  // training fitness in the run's objectives ((perf, gen) or (perf, gen, sample)); all 0 for
  // an invalid or unevaluated one
  std::vector<Objectives> parents;
  std::vector<bool> on_front;  // per parent: in the first front
  double hypervolume = 0;      // of the front's distinct points, reference 0 in every objective
  int children = 0, cache_hits = 0, invalid = 0;
  int evaluations = 0;  // new functional hashes of the generation (warm start included in 0)
  int diverged = 0, early_stopped = 0, failed = 0;
  double job_seconds = 0;             // summed wall time of those evaluations' jobs
  std::vector<std::string> failures;  // "hash: reason" of the failed ones
};

struct SweepInfo {
  std::string name, param;
  double training_value = 0;
};

struct ReportData {
  std::string store_path;
  ExperimentConfig config;
  std::string config_toml, config_hash;
  std::string run_version;  // the metapg that ran it, as the store recorded ("" before that)
  nlohmann::json machines = nlohmann::json::array();
  JobCounts jobs;
  RunSummary summary;
  bool validated = false;                     // meta-validation has finished
  std::vector<ParetoEntry> pareto;            // Evolution::Results() (empty before validation)
  std::vector<std::string> pareto_equations;  // per pareto entry
  std::vector<GenerationData> generations;
  std::vector<SweepInfo> sweeps;
  // the validated front (or, before validation, the latest generation's training front)
  // and the warm start, which comes first
  std::vector<AlgorithmData> algorithms;
  // a tune of SAC to compare with (`metapg report DIR --tune SAC_DIR`): its best-performance
  // and best-generalizability configurations beside the Pareto set and in the paper's table
  std::optional<StoredTune> tuned_sac;
  std::string tuned_sac_dir;
  // blend curves to draw over the Pareto set (`metapg report DIR --blend BLEND_DIR ...`)
  std::vector<BlendCurve> blends;
};

ReportData ReadReportData(ExperimentStore& store);

}  // namespace metapg
