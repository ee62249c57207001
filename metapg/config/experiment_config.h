#pragma once

// The experiment file of `metapg evolve` (TOML):
//
//   [experiment]            # EvolutionSettings, plus env and preset
//   env = "pendulum"
//   preset = "quick"        # base of [training]: PresetOptions(preset, env)
//   population = 16
//   [training]              # any key of TrainingSettings(), typed naturally
//   "learner.batch" = 64    # or the nested form: [training.learner] batch = 64
//   "agent.hidden" = [64, 64]
//   [workers]               # WorkerSettings
//   count = 2
//   [genome]                # optional: settings that evolve with the graph (genome_config.h)
//   "agent.learning_rate" = [1e-4, 3e-4, 1e-3]
//
// The structs hold the defaults; each field's one-line description lives in the field table
// (config_fields.h), which the parser, ResolvedConfigToml and docs/CONFIG.md share. Errors are
// InputErrors of one line: "file:line:column: section.key: what was expected".

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "metapg/config/genome_config.h"
#include "metapg/fitness/candidate.h"
#include "metapg/fitness/training_settings.h"

namespace metapg {

struct EvolutionSettings {
  uint64_t seed = 0;  // every random stream derives from it
  int population = 1000;
  int offspring = 1000;
  int generations = 10;
  int max_graph_size = 60;
  std::string warm_start = "sac";
  int repeats = 1;
  std::vector<uint64_t> validation_seeds = {1000, 1001, 1002, 1003, 1004,
                                            1005, 1006, 1007, 1008, 1009};
  std::string validate = "final";  // "final" or "all"
  double node_mutation_probability = 0.5;
  // what NSGA-II maximizes: {"perf", "gen"} (Eq. 1-3) or {"perf", "gen", "sample"}
  // (fitness/sample_efficiency.h)
  std::vector<std::string> objectives = {"perf", "gen"};
};

struct WorkerSettings {
  int count = 0;  // 0: one per core
  double evaluation_timeout_seconds = 3600;
  int memory_limit_mb = 4096;  // 0: no limit
  int max_attempts = 2;
  double lease_seconds = 60;
};

struct ExperimentConfig {
  std::string source;  // the file name, for messages; not part of the config's identity
  EvolutionSettings evolution;
  WorkerSettings workers;
  std::string env = "pendulum";
  std::string preset = "paper";
  // resolved: PresetOptions(preset, env), then the [training] overrides; its seeds are S_train.
  CandidateOptions training = PresetOptions("paper", "pendulum");
  // [genome]: training settings evolved with the graph (genome_config.h); empty: none.
  GenomeConfig genome;
};

// Reads and checks a file; a missing file is an InputError naming it.
ExperimentConfig LoadExperimentConfig(const std::string& path);

// `source` names the text in messages (usually its file name).
ExperimentConfig ParseExperimentConfig(std::string_view toml_text, std::string_view source);

// The config with each "KEY=VALUE" of `sets` (`--set`, in order) applied to [training], then
// checked across fields as a file is. Its source becomes "FILE --set KEY=VALUE ...", which
// ResolvedConfigToml's header records. No sets: the config unchanged.
ExperimentConfig WithTrainingOverrides(ExperimentConfig config,
                                       const std::vector<std::string>& sets);

// Every field, resolved (preset applied), with its description as a comment: written next to
// the results. Parsing it back gives an equal config.
std::string ResolvedConfigToml(const ExperimentConfig& config);

// 16 hex digits, of the resolved values only: comments and the source name do not count, so
// rewording a description does not orphan a stored experiment.
std::string ConfigHash(const ExperimentConfig& config);

// One line per key whose resolved value differs, in file order
// ("experiment.population: 20 -> 30"); empty when the configs are equal. For refusing to
// resume an experiment with a changed config.
std::vector<std::string> ConfigDifferences(const ExperimentConfig& stored,
                                           const ExperimentConfig& given);

}  // namespace metapg
