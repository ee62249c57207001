// metapg tune: hyperparameter tuning of one algorithm on one environment (App. G.7), on a
// crash-safe store with worker processes; `metapg show DIR` prints a tune's full table.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "apps/metapg/commands.h"
#include "metapg/core/error.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/offered_inputs.h"
#include "metapg/rl/task_inputs.h"
#include "metapg/search/algorithm_source.h"
#include "metapg/search/failed_evaluations.h"
#include "metapg/search/interrupt.h"
#include "metapg/search/stored_data.h"
#include "metapg/search/tune_output.h"
#include "metapg/search/tune_session.h"

namespace metapg::cli {
namespace {

namespace fs = std::filesystem;

struct TuneArgs {
  std::string algorithm;  // empty: BaselineAlgorithm of the config
  TuneBaseArgs base;
  std::string space_path;
  std::string out;
  bool resume = false;
};

void RunTune(const TuneArgs& args) {
  if (args.out.empty()) throw InputError("tune: give --out DIR");
  ExperimentConfig config;
  TuneSpec spec;
  const bool given = !args.base.config_path.empty() || !args.base.env.empty();
  if (args.resume && !given) {
    // the stored tune as it was started, with today's worker count
    const fs::path path = fs::path(args.out) / "experiment.db";
    if (!fs::exists(path)) throw InputError(path.string() + ": no tune to resume");
    std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(path.string());
    if (!IsTuneStore(*store)) throw InputError(args.out + ": holds an evolution run, not a tune");
    config = LoadStoredConfig(*store);
    spec = LoadStoredTuneSpec(*store);
    if (args.base.workers >= 0) config.workers.count = args.base.workers;
  } else {
    config = TuneBaseConfig(args.base);
    const std::string name = args.algorithm.empty() ? BaselineAlgorithm(config) : args.algorithm;
    const Algorithm algorithm = ResolveAlgorithm(name);
    // before any directory is made: a graph reading done_t on a task that never terminates
    CheckInputsOffered(GraphFromJson(algorithm.graph_json, name),
                       TaskGraphInputs(config.env, config.training.train.trainer), name,
                       config.env);
    spec.algorithm = algorithm.name;
    spec.graph_json = algorithm.graph_json;
    spec.graph_hash = algorithm.graph_hash;
    spec.space = args.space_path.empty() ? DefaultTuneSpace(config.training.train.trainer)
                                         : LoadTuneSpace(args.space_path, config.training);
  }
  TuneResult result;
  try {
    result = RunTuneSession(args.out, spec, config, {.resume = args.resume});
  } catch (const Interrupted& e) {
    throw Interrupted("interrupted: " + std::string(e.what()) +
                          "; resume with: metapg tune --resume --out " + args.out,
                      e.requeued());
  }
  std::printf("\n%s", FormatTuneSummary(result).c_str());
  std::printf("\nwrote %s/tune.json and %s/tune.csv; every configuration: metapg show %s\n",
              args.out.c_str(), args.out.c_str(), args.out.c_str());
  ThrowIfFailed(TuneFailures(result), "tune " + args.out);
}

}  // namespace

void AddTuneCommand(CLI::App& app) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* tune = app.add_subcommand(
      "tune", "tune an algorithm's hyperparameters (grid of Table 7, or --space FILE)");
  tune->add_option("--algorithm", args->algorithm,
                   "sac, sac_done, a graph file, or RUN_DIR@HASH / RUN_DIR@perf / RUN_DIR@gen "
                   "(default sac; sac_discrete on a discrete task; ppo or ppo_continuous on "
                   "train.family=on_policy)");
  tune->add_option("--config", args->base.config_path,
                   "experiment file whose env, preset, [training] and validation seeds to use");
  tune->add_option("--env", args->base.env, "environment (instead of --config)");
  tune->add_option("--preset", args->base.preset, "with --env: paper or quick (default quick)");
  tune->add_option("--set", args->base.sets, "KEY=VALUE training setting (repeatable)");
  tune->add_option("--space", args->space_path,
                   "search space (TOML: [grid], optional [halving]); default Table 7");
  tune->add_option("--out", args->out, "output directory (its own experiment store)");
  tune->add_option("--workers", args->base.workers, "worker processes (0: one per core)")
      ->check(CLI::NonNegativeNumber);
  tune->add_flag("--resume", args->resume, "continue the tune stored in --out");
  tune->callback([args] { RunTune(*args); });
}

}  // namespace metapg::cli
