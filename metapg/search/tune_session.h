#pragma once

// One tune in its own directory (DIR/experiment.db, DIR/config.toml, DIR/tune.json and
// DIR/tune.csv), run by worker processes: `metapg tune` runs one, `metapg transfer` several.
// A new directory gets the config, the kind and the spec; an existing one is resumed when
// allowed and its stored config and spec match the given ones (the worker settings may
// change), else refused with the differences.

#include <string>
#include <vector>

#include "metapg/config/experiment_config.h"
#include "metapg/search/tune.h"

namespace metapg {

// The settings a tune starts from: an experiment file (`--config`: its env, preset, seed,
// [training], validation seeds and [workers]; its search fields are not used), or an
// environment and preset (validation seeds 1000, 1001, ... as many as the training seeds),
// then each KEY=VALUE of `sets` applied to the training settings.
struct TuneBaseArgs {
  std::string config_path;
  std::string env;
  std::string preset = "quick";
  std::vector<std::string> sets;
  int workers = -1;  // worker processes; negative keeps the config's
};
ExperimentConfig TuneBaseConfig(const TuneBaseArgs& args);

struct TuneSessionOptions {
  bool resume = false;       // the directory may hold this tune already
  bool print_status = true;  // a status line on stdout
};

// Throws Interrupted (interrupt.h) on Ctrl-C with the jobs requeued.
TuneResult RunTuneSession(const std::string& dir, const TuneSpec& spec,
                          const ExperimentConfig& config, const TuneSessionOptions& options);

// The stored config with `given`'s worker settings, after checking that `dir` holds the same
// tune; for --resume without a config given.
std::string TuneDifferences(const TuneSpec& stored_spec, const ExperimentConfig& stored,
                            const TuneSpec& spec, const ExperimentConfig& given);

}  // namespace metapg
