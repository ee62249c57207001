// metapg evolve: Algorithm 1 end to end, on a crash-safe store with worker processes.
// metapg worker: one worker process (started by evolve, or by hand or a cluster's scheduler on
// any machine that reaches a shared store).
// metapg show: the Pareto table of a finished or running experiment.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <tuple>

#include "apps/metapg/commands.h"
#include "metapg/config/experiment_config.h"
#include "metapg/config/warmup_check.h"
#include "metapg/core/cores.h"
#include "metapg/core/error.h"
#include "metapg/report/html_report.h"
#include "metapg/report/run_environment.h"
#include "metapg/search/engine_fingerprint.h"
#include "metapg/search/evolution.h"
#include "metapg/search/evolution_eta.h"
#include "metapg/search/failed_evaluations.h"
#include "metapg/search/interrupt.h"
#include "metapg/search/objective_set.h"
#include "metapg/search/results_output.h"
#include "metapg/search/run_tables.h"
#include "metapg/search/stored_data.h"
#include "metapg/search/tune_output.h"
#include "metapg/search/worker.h"
#include "metapg/search/worker_pool.h"
#include "metapg/store/experiment_store.h"
#include "metapg/tensor/precision.h"

namespace metapg::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kStoreFile = "experiment.db";

struct EvolveArgs {
  std::string config_path;
  std::string out;
  std::string store;  // a shared store (path or postgresql:// URI); empty: OUT/experiment.db
  int workers = -1;
  bool resume = false;
  std::vector<std::string> sets;  // --set KEY=VALUE of [training], as train and tune take
};

// " (41% 7%)": how far each running job's training is, as its worker last reported.
std::string RunningProgress(const std::vector<double>& fractions) {
  if (fractions.empty()) return "";
  std::string out = " (";
  for (size_t i = 0; i < fractions.size(); ++i) {
    if (i > 0) out += " ";
    out += std::to_string(static_cast<int>(100 * fractions[i])) + "%";
  }
  return out + ")";
}

std::string StatusLine(const EvolutionProgress& p) {
  char line[640];
  const std::string eta = FormatEta(p.eta_seconds);
  std::snprintf(line, sizeof line,
                "[%s] repeat %d/%d  generation %d/%d  evaluations done %d, running %d%s, queued "
                "%d, failed %d  children %d (cache hits %d, invalid %d)  diverged %d  front %d  "
                "hypervolume %.4f  elapsed %ds  ETA %s",
                p.stage.c_str(), p.repeat + 1, p.repeats, p.generation, p.generations, p.jobs.done,
                p.jobs.running, RunningProgress(p.running_progress).c_str(), p.jobs.queued,
                p.jobs.failed, p.children, p.cache_hits, p.invalid, p.diverged, p.front_size,
                p.hypervolume, static_cast<int>(p.elapsed_seconds), eta.c_str());
  return line;
}

// A live status line on a terminal; plain log lines, at most one every 10 s or on a change of
// generation, when the output is a file or a pipe.
class StatusPrinter {
 public:
  // `cores`: what the ETA was estimated for (the long-run note's core-hours)
  explicit StatusPrinter(int cores) : tty_(isatty(STDOUT_FILENO)), cores_(cores) {}
  void operator()(const EvolutionProgress& p) {
    if (const std::string note = noted_ ? "" : LongRunNote(p.eta_seconds, cores_); !note.empty()) {
      EndLine();
      std::printf("%s\n", note.c_str());
      noted_ = true;
    }
    const std::string line = StatusLine(p);
    if (tty_) {
      std::printf("\r\033[K%s", line.c_str());
      ended_ = false;
    } else if (p.generation != last_generation_ || p.stage != last_stage_ ||
               p.elapsed_seconds - last_print_ >= 10) {
      std::printf("%s\n", line.c_str());
      last_print_ = p.elapsed_seconds;
    }
    last_generation_ = p.generation;
    last_stage_ = p.stage;
    std::fflush(stdout);
  }
  ~StatusPrinter() { EndLine(); }
  // Ends the live line on a terminal, so what follows starts on a line of its own.
  void EndLine() {
    if (tty_ && !ended_) std::printf("\n");
    ended_ = true;
    std::fflush(stdout);
  }

 private:
  bool tty_;
  int cores_;
  bool noted_ = false;  // the long-run note is printed once
  bool ended_ = false;
  int last_generation_ = -1;
  std::string last_stage_;
  double last_print_ = -1e9;
};

// Rewrites DIR/report.html when a generation is saved or a stage begins, so a user can keep it
// open during a long run. A report that cannot be written (the JavaScript bundles missing,
// say) is a warning, once: the run goes on without it.
class ReportRefresher {
 public:
  ReportRefresher(ExperimentStore& store, std::string out) : store_(store), out_(std::move(out)) {}
  void operator()(const EvolutionProgress& p) {
    const std::tuple<int, int, std::string> step{p.repeat, p.generation, p.stage};
    if (step == last_) return;
    last_ = step;
    Write();
  }
  // Returns whether the report was written.
  bool Write() {
    if (disabled_) return false;
    try {
      if (!assets_) assets_ = LoadWebAssets(WebDir());
      WriteHtmlReport(store_, DefaultReportPath(out_), *assets_);
      return true;
    } catch (const std::exception& e) {  // the report is a view: it never stops the run
      std::fprintf(stderr, "\nwarning: no report: %s\n", e.what());
      disabled_ = true;
      return false;
    }
  }

 private:
  ExperimentStore& store_;
  std::string out_;
  std::optional<WebAssets> assets_;
  std::tuple<int, int, std::string> last_{-1, -1, ""};
  bool disabled_ = false;
};

// Local workers train on this machine, so one that cannot run the experiment's precision
// refuses before any work. A coordinator only (a shared store, no local workers) trains
// nothing: a login node without native bf16 can coordinate a bf16 experiment whose workers
// have it.
void RequirePrecisionForLocalWorkers(ExperimentConfig config, int workers_arg, bool shared) {
  if (workers_arg >= 0) config.workers.count = workers_arg;
  const Precision precision = config.training.train.learner.precision;
  if (LocalWorkerCount(config, shared) > 0) {
    RequirePrecisionSupported(precision);
  } else if (!PrecisionUnsupportedReason(precision).empty()) {
    std::printf(
        "note: this machine could not train engine.precision = \"%s\" (no native "
        "kernel for it in oneDNN here); coordinating only, it trains nothing: the workers must "
        "have "
        "it\n",
        ToString(precision).c_str());
  }
}

void Evolve(const EvolveArgs& args) {
  if (args.config_path.empty() && !args.resume) {
    throw InputError("evolve: give a config file, or --resume --out DIR");
  }
  std::string out = args.out;
  if (out.empty()) {
    if (args.config_path.empty())
      throw InputError("evolve --resume: give the experiment's --out DIR");
    out = "runs/" + fs::path(args.config_path).stem().string();
  }
  // with --store, workers elsewhere share the store (docs/CLUSTER.md)
  const bool shared = !args.store.empty();
  const fs::path store_path = shared ? fs::path(args.store) : fs::path(out) / kStoreFile;
  const bool exists = ExperimentStore::IsPostgresLocation(args.store)
                          ? ExperimentStore::Open(args.store)->GetMeta("config").has_value()
                          : fs::exists(store_path);
  if (exists && !args.resume) {
    throw InputError(out +
                     ": already holds an experiment; pass --resume to continue it, or "
                     "choose another --out");
  }
  if (!exists && args.resume) throw InputError(store_path.string() + ": no experiment to resume");
  // a bad config must not leave an empty experiment behind that blocks the corrected rerun
  std::optional<ExperimentConfig> fresh;
  if (!args.resume) {
    fresh = WithTrainingOverrides(LoadExperimentConfig(args.config_path), args.sets);
    if (const std::string reason = NeverLearnsReason(fresh->training); !reason.empty()) {
      throw InputError(fresh->source + ": " + reason);
    }
    RequirePrecisionForLocalWorkers(*fresh, args.workers, shared);
  }
  fs::create_directories(out);
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(store_path.string());

  ExperimentConfig config;
  if (args.resume) {
    config = LoadStoredConfig(*store);
    // where it came from (the file and its --set), for the messages and the resolved header
    if (const std::optional<std::string> source = store->GetMeta("config_source")) {
      config.source = *source;
    }
    // the file and the --set overrides are checked like the file alone: together they must
    // give the stored config; --set alone is checked against the stored config
    if (!args.config_path.empty() || !args.sets.empty()) {
      ExperimentConfig given;
      try {
        given = WithTrainingOverrides(
            args.config_path.empty() ? config : LoadExperimentConfig(args.config_path), args.sets);
      } catch (const InputError& e) {
        // e.g. --set train.family=off_policy on a run from ppo: refused by the checks across
        // fields before any difference can be listed
        throw InputError("refusing to resume " + out + ": " + e.what());
      }
      // other objectives would rank the stored generations by another fitness: one line
      if (const std::string reason = ObjectivesChangeReason(config, given); !reason.empty()) {
        throw InputError("refusing to resume " + out + ": " + reason);
      }
      std::vector<std::string> differences;
      for (const std::string& d : ConfigDifferences(config, given)) {
        if (d.rfind("workers.", 0) != 0) differences.push_back(d);  // workers do not change results
      }
      if (!differences.empty()) {
        std::string list;
        for (const std::string& d : differences) list += "\n  " + d;
        list += "\n(it was started from " + config.source + ")";
        throw InputError("refusing to resume " + out + " with a changed config (" +
                         (args.config_path.empty()
                              ? std::string("--set")
                              : args.config_path + (args.sets.empty() ? "" : " and --set")) +
                         "):" + list);
      }
      config.workers = given.workers;
    }
  } else {
    config = *fresh;
    store->SetMeta("config_source", config.source);
    store->SetMeta("config", ResolvedConfigToml(config));
    store->SetMeta("config_hash", ConfigHash(config));
  }
  if (args.workers >= 0) config.workers.count = args.workers;
  if (args.resume) RequirePrecisionForLocalWorkers(config, -1, shared);
  {
    std::ofstream resolved(fs::path(out) / "config.toml");
    resolved << ResolvedConfigToml(config);
  }
  // the workers read the config from the store: keep their settings current there
  store->SetMeta("config", ResolvedConfigToml(config));
  RecordRunEnvironment(*store);  // the version and this machine, for the report

  RecordEngine(*store);  // what a worker from another machine must match
  store->SetMeta("state", "running");
  // only one coordinator runs on a store: jobs still marked running belong to workers of a
  // coordinator that died (they died with it), so they go back to the queue at once. On a
  // shared store they may be live workers' elsewhere: their leases decide.
  if (const int requeued = shared ? 0 : store->RequeueRunningJobs(); requeued > 0) {
    std::printf("requeued %d evaluation(s) left running by the previous coordinator\n", requeued);
  }
  std::printf("%s %s -> %s (store %s)\n", args.resume ? "resuming" : "starting",
              config.source.c_str(), out.c_str(), store_path.string().c_str());
  const InterruptHandler interrupts;
  WorkerPool pool(
      config, CurrentExecutable(), store_path.string(),
      [] { return InterruptHandler::Requested(); }, shared);
  std::printf("%d worker processes, population %d, offspring %d, %d generations, %d repeat(s)\n",
              pool.size(), config.evolution.population, config.evolution.offspring,
              config.evolution.generations, config.evolution.repeats);
  StatusPrinter printer(CountOrCores(config.workers.count));
  ReportRefresher report(*store, out);
  Evolution evolution(config, *store, pool, [&](const EvolutionProgress& p) {
    printer(p);
    report(p);
  });
  try {
    evolution.Run();
  } catch (const Interrupted& e) {
    printer.EndLine();
    throw Interrupted("interrupted: " + std::string(e.what()) +
                          "; resume with: metapg evolve --resume --out " + out,
                      e.requeued());
  }
  store->SetMeta("state", "finished");  // workers of their own exit
  const std::vector<ParetoEntry> results = evolution.Results();
  WriteResults(out, results, *store, HasSampleObjective(config));
  std::printf("\n%s", FormatParetoTable(
                          results, {.all = false, .dir = out, .sample = HasSampleObjective(config)})
                          .c_str());
  std::printf("%s", FormatRunSummary(evolution.Summarize()).c_str());
  std::printf("\nwrote %s/pareto.json, %s/pareto.csv and %s/graphs/\n", out.c_str(), out.c_str(),
              out.c_str());
  if (report.Write()) {
    std::printf("report: %s (open it in a browser; it needs no server or network)\n",
                DefaultReportPath(out).c_str());
  }
  // every file written and the run finished: a failed meta-validation is exit 4, one line
  // (failed meta-training is a low score the search ranked, not counted)
  ThrowIfFailed(ParetoTableFailures(results), "evolve " + out);
}

struct ShowArgs {
  std::string dir;  // an output directory or a store's postgresql:// URI
  bool all = false;
  bool tables = false;
  std::string tune_dir;  // with --tables: a tune of SAC for the "SAC HPT" rows
  std::string csv;       // with --tables: also write the table as CSV here
};

void Show(const ShowArgs& args) {
  const std::string& dir = args.dir;
  const bool url = ExperimentStore::IsPostgresLocation(dir);
  const fs::path store_path = url ? fs::path(dir) : fs::path(dir) / kStoreFile;
  if (!url && !fs::exists(store_path)) {
    throw InputError(store_path.string() + ": no experiment here");
  }
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(store_path.string());
  if (IsTuneStore(*store)) {  // a tune's directory: its whole table
    const StoredTune tune = ReadTuneDir(dir);
    std::printf("%s: tune of %s on %s\n%s\n%s", dir.c_str(), tune.spec.algorithm.c_str(),
                tune.config.env.c_str(), FormatTuneTable(tune.result).c_str(),
                FormatTuneSummary(tune.result).c_str());
    ThrowIfFailed(TuneFailures(tune.result), dir);  // after the table: exit 4, one line
    return;
  }
  const ExperimentConfig config = LoadStoredConfig(*store);
  if (args.tables) {
    InProcessRunner unused(config);
    const std::vector<ParetoEntry> results = Evolution(config, *store, unused).Results();
    if (results.empty()) throw InputError(dir + ": meta-validation has not run yet");
    std::optional<StoredTune> sac;
    if (!args.tune_dir.empty()) sac = ReadTuneDir(args.tune_dir);
    std::printf("%s", RunComparisonMarkdown(config, results, sac).c_str());
    if (!args.csv.empty()) {
      std::ofstream(args.csv) << ScoreTableCsv(
          RunComparisonRows(results, sac, config.evolution.warm_start), HasSampleObjective(config));
      std::printf("\nwrote %s\n", args.csv.c_str());
    }
    ThrowIfFailed(ScoreTableFailures(RunComparisonRows(results, sac, config.evolution.warm_start)),
                  dir + " --tables");
    return;
  }
  const bool all = args.all;
  const JobCounts jobs = store->CountJobs();
  std::printf("%s: evaluations done %d, running %d, queued %d, failed %d\n", dir.c_str(), jobs.done,
              jobs.running, jobs.queued, jobs.failed);
  InProcessRunner unused(config);
  Evolution evolution(config, *store, unused);
  const std::vector<ParetoEntry> results = evolution.Results();
  if (results.empty()) {
    std::printf("meta-validation has not run yet.\n%s",
                FormatTrainingFront(*store, HasSampleObjective(config)).c_str());
  } else {
    std::printf("%s", FormatParetoTable(
                          results, {.all = all, .dir = dir, .sample = HasSampleObjective(config)})
                          .c_str());
  }
  std::printf("%s", FormatRunSummary(evolution.Summarize()).c_str());
  ThrowIfFailed(ParetoTableFailures(results), dir);  // after the table: exit 4, one line
}

}  // namespace

void AddEvolveCommands(CLI::App& app) {
  auto args = std::make_shared<EvolveArgs>();
  CLI::App* evolve = app.add_subcommand("evolve", "run MetaPG's evolution (Algorithm 1)");
  evolve->add_option("config", args->config_path,
                     "experiment file (TOML), e.g. configs/quick/pendulum.toml");
  evolve->add_option("--out", args->out, "output directory (default runs/<config name>)");
  evolve->add_option("--store", args->store,
                     "a store that workers elsewhere share: a postgresql:// URI or a path "
                     "(default: OUT/experiment.db, local workers only; docs/CLUSTER.md)");
  evolve
      ->add_option("--workers", args->workers,
                   "local worker processes (0: one per core; with --store, 0: none)")
      ->check(CLI::NonNegativeNumber);
  evolve->add_option("--set", args->sets,
                     "KEY=VALUE training setting (repeatable; `metapg train --list-settings`): "
                     "applied to [training] and stored; a resume must give the same");
  evolve->add_flag("--resume", args->resume, "continue the experiment stored in --out");
  evolve->callback([args] { Evolve(*args); });

  auto show_args = std::make_shared<ShowArgs>();
  CLI::App* show =
      app.add_subcommand("show", "print the Pareto table of an experiment (or a tune's table)");
  show->add_option("dir", show_args->dir,
                   "the experiment's output directory, or its store's postgresql:// URI")
      ->required();
  show->add_flag("--all", show_args->all,
                 "every meta-validated algorithm, not only the front, the warm start and the "
                 "next few");
  show->add_flag("--tables", show_args->tables,
                 "the paper's Table 1/4-6 layout: Pareto set, warm start (and tuned SAC)");
  show->add_option("--tune", show_args->tune_dir,
                   "with --tables: a `metapg tune` directory of SAC for the SAC HPT rows");
  show->add_option("--csv", show_args->csv, "with --tables: also write the table as CSV here");
  show->callback([show_args] { Show(*show_args); });

  auto worker_args = std::make_shared<WorkerOptions>();
  CLI::App* worker = app.add_subcommand(
      "worker",
      "claim and evaluate the jobs of a store until the experiment is finished (evolve starts "
      "its own; start more on any machine that reaches a shared store)");
  worker->add_option("--store", worker_args->store, "the experiment store (path or URI)")
      ->required();
  worker->add_option("--name", worker_args->name, "this worker's lease name (default host:pid)");
  worker
      ->add_option("--threads", worker_args->threads,
                   "threads per evaluation (default 1, more when nothing else is queued)")
      ->check(CLI::PositiveNumber);
  worker->add_flag("--pool", worker_args->pool, "started by evolve's pool")->group("");
  worker->callback([worker_args] { RunWorker(*worker_args); });
}

}  // namespace metapg::cli
