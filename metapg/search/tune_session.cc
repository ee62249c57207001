#include "metapg/search/tune_session.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "metapg/config/warmup_check.h"
#include "metapg/core/cores.h"
#include "metapg/core/error.h"
#include "metapg/fitness/training_settings.h"
#include "metapg/search/evaluate_job.h"
#include "metapg/search/evolution_eta.h"
#include "metapg/search/interrupt.h"
#include "metapg/search/stored_data.h"
#include "metapg/search/tune_output.h"
#include "metapg/search/tune_trial.h"
#include "metapg/search/worker_pool.h"
#include "metapg/tensor/precision.h"

namespace metapg {
namespace {

namespace fs = std::filesystem;

// A status line: live on a terminal, at most every 10 s (or on a new stage) in a log.
class TuneStatus {
 public:
  // `cores`: what the ETA was estimated for (the long-run note's core-hours)
  TuneStatus(bool enabled, int cores)
      : enabled_(enabled), tty_(isatty(STDOUT_FILENO)), cores_(cores) {}
  ~TuneStatus() {
    if (enabled_ && tty_) std::printf("\n");
  }
  void operator()(const TuneProgress& p) {
    if (!enabled_) return;
    if (const std::string note = noted_ ? "" : LongRunNote(p.eta_seconds, cores_); !note.empty()) {
      if (tty_) std::printf("\r\033[K");  // in place of the live line, which follows it
      std::printf("%s\n", note.c_str());
      noted_ = true;
    }
    char line[256];
    const std::string stage =
        p.stage == "rung" ? "rung " + std::to_string(p.rung + 1) + "/" + std::to_string(p.rungs)
                          : p.stage;
    const std::string eta = FormatEta(p.eta_seconds);
    std::snprintf(line, sizeof line,
                  "[%s] %d trials  done %d, running %d, queued %d, failed %d  elapsed %ds  ETA %s",
                  stage.c_str(), p.trials, p.jobs.done, p.jobs.running, p.jobs.queued,
                  p.jobs.failed, static_cast<int>(p.elapsed_seconds), eta.c_str());
    if (tty_) {
      std::printf("\r\033[K%s", line);
    } else if (stage != last_stage_ || p.elapsed_seconds - last_print_ >= 10) {
      std::printf("%s\n", line);
      last_print_ = p.elapsed_seconds;
    }
    last_stage_ = stage;
    std::fflush(stdout);
  }

 private:
  bool enabled_, tty_;
  int cores_;
  bool noted_ = false;  // the long-run note is printed once
  std::string last_stage_;
  double last_print_ = -1e9;
};

// A trial whose training never leaves the replay warm-up scores an untrained policy: refused
// when every trial of the full budget would, else one warning a budget that has such trials
// (a short rung, or some of the grid's configurations).
void CheckTrialsLearn(const TuneSpec& spec, const ExperimentConfig& config) {
  const std::vector<Configuration> configurations = EnumerateConfigurations(spec.space);
  std::vector<TrialBudget> budgets = spec.space.halving.rungs;
  budgets.push_back(
      {config.training.train.training_episodes, static_cast<int>(config.training.seeds.size())});
  for (size_t r = 0; r < budgets.size(); ++r) {
    size_t never = 0;
    std::string reason, example;  // the first configuration's
    for (const Configuration& c : configurations) {
      const std::string why = NeverLearnsReason(TrialConfig(config, {c, budgets[r]}).training);
      if (why.empty()) continue;
      if (never++ == 0) {
        reason = why;
        example = c.empty() ? why : ConfigurationText(c) + ": " + why;
      }
    }
    if (never == 0) continue;
    const bool full = r + 1 == budgets.size();
    if (full && never == configurations.size()) {
      throw InputError(config.source + ": " + reason +
                       (never > 1 ? " (in all " + std::to_string(never) + " configurations)" : ""));
    }
    const std::string budget = full ? "the full budget" : "rung " + std::to_string(r + 1);
    std::fprintf(stderr,
                 "warning: %s (train.episodes = %d): %zu of %zu configurations never leave the "
                 "warm-up, so they score untrained policies; e.g. %s\n",
                 budget.c_str(), budgets[r].episodes, never, configurations.size(),
                 (never == configurations.size() ? reason : example).c_str());
  }
}

}  // namespace

ExperimentConfig TuneBaseConfig(const TuneBaseArgs& args) {
  if (!args.config_path.empty() && !args.env.empty()) {
    throw InputError("give --config FILE or --env NAME, not both (the file names its env)");
  }
  ExperimentConfig config;
  if (!args.config_path.empty()) {
    config = LoadExperimentConfig(args.config_path);
  } else {
    if (args.env.empty()) throw InputError("give --config FILE or --env NAME");
    config = ParseExperimentConfig(
        "[experiment]\nenv = \"" + args.env + "\"\npreset = \"" + args.preset + "\"\n",
        "--env " + args.env + " --preset " + args.preset);
  }
  ApplySettings(config.training, args.sets);
  if (args.config_path.empty()) {
    config.evolution.validation_seeds.clear();
    for (size_t i = 0; i < config.training.seeds.size(); ++i) {
      config.evolution.validation_seeds.push_back(1000 + i);
    }
  }
  if (args.workers >= 0) config.workers.count = args.workers;
  // the checks across fields (validation seeds disjoint from the training seeds, ...)
  const std::string source = config.source.empty() ? "the tune's settings" : config.source;
  config = ParseExperimentConfig(ResolvedConfigToml(config), source);
  return config;
}

std::string TuneDifferences(const TuneSpec& stored_spec, const ExperimentConfig& stored,
                            const TuneSpec& spec, const ExperimentConfig& given) {
  std::string out;
  for (const std::string& d : ConfigDifferences(stored, given)) {
    if (d.rfind("workers.", 0) != 0) out += "\n  " + d;  // workers do not change results
  }
  if (stored_spec.graph_hash != spec.graph_hash) {
    out += "\n  algorithm: " + stored_spec.algorithm + " (" + stored_spec.graph_hash + ") -> " +
           spec.algorithm + " (" + spec.graph_hash + ")";
  }
  if (!(stored_spec.space == spec.space)) {
    out += "\n  search space: " + TuneSpaceToJson(stored_spec.space).dump() + " -> " +
           TuneSpaceToJson(spec.space).dump();
  }
  return out;
}

TuneResult RunTuneSession(const std::string& dir, const TuneSpec& spec,
                          const ExperimentConfig& config, const TuneSessionOptions& options) {
  const fs::path store_path = fs::path(dir) / "experiment.db";
  const bool exists = fs::exists(store_path);
  if (exists && !options.resume) {
    throw InputError(dir +
                     ": already holds an experiment; pass --resume to continue it, or "
                     "choose another --out");
  }
  RequirePrecisionSupported(config.training.train.learner.precision);
  if (!exists) CheckTrialsLearn(spec, config);  // before the directory: a refusal leaves none
  fs::create_directories(dir);
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(store_path.string());
  if (exists && store->GetMeta("config")) {
    if (!IsTuneStore(*store)) throw InputError(dir + ": holds an evolution run, not a tune");
    const std::string differences =
        TuneDifferences(LoadStoredTuneSpec(*store), LoadStoredConfig(*store), spec, config);
    if (!differences.empty()) {
      throw InputError("refusing to resume " + dir + " with a different tune:" + differences);
    }
  } else {
    store->SetMeta(kTuneSpecKey, TuneSpecToJson(spec).dump());
    store->SetMeta(kExperimentKindKey, kTuneKind);
    store->SetMeta("config_hash", ConfigHash(config));
  }
  // the workers read the config (their settings included) from the store
  store->SetMeta("config", ResolvedConfigToml(config));
  std::ofstream(fs::path(dir) / "config.toml") << ResolvedConfigToml(config);
  if (const int requeued = store->RequeueRunningJobs(); requeued > 0 && options.print_status) {
    std::printf("requeued %d trial(s) left running by the previous coordinator\n", requeued);
  }
  const InterruptHandler interrupts;
  WorkerPool pool(config, CurrentExecutable(), store_path.string(),
                  [] { return InterruptHandler::Requested(); });
  if (options.print_status) {
    std::printf("%s %s on %s (%s): %zu configurations, %zu rung(s), %d worker processes -> %s\n",
                exists ? "resuming tune of" : "tuning", spec.algorithm.c_str(), config.env.c_str(),
                config.preset.c_str(), CountConfigurations(spec.space),
                spec.space.halving.rungs.size() + 1, pool.size(), dir.c_str());
  }
  TuneResult result;
  {
    TuneStatus status(options.print_status, CountOrCores(config.workers.count));
    Tune tune(spec, config, *store, &pool, [&](const TuneProgress& p) { status(p); });
    result = tune.Run();
  }
  WriteTuneResults(dir, result, spec, config);
  return result;
}

}  // namespace metapg
