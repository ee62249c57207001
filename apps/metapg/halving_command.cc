// metapg halving: how well successive-halving schedules find the exhaustive grid's winners,
// and at what fraction of its training. It copies a finished full-grid tune's store and runs
// each schedule on the copy: a promoted configuration's full-budget trial is the very trial
// the grid ran (same key), so only the short rungs train, while each schedule's cost is
// counted from every trial it used, as a fresh run of it would spend.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "apps/metapg/commands.h"
#include "metapg/core/error.h"
#include "metapg/search/interrupt.h"
#include "metapg/search/tune_output.h"
#include "metapg/search/worker_pool.h"

namespace metapg::cli {
namespace {

namespace fs = std::filesystem;

struct HalvingArgs {
  std::string full_dir;
  std::vector<std::string> spaces;
  std::string out;
  int workers = -1;
};

std::string ScheduleText(const HalvingSchedule& h) {
  std::string out;
  for (const TrialBudget& r : h.rungs) {
    out += std::to_string(r.episodes) + " ep x " + std::to_string(r.seeds) + " seed(s), ";
  }
  char keep[32];
  std::snprintf(keep, sizeof keep, "keep %.3g", h.keep);
  return out + keep;
}

// 1 for the best of the full grid by the score, 2 for the next, ...
int FullRank(const TuneResult& full, size_t index, bool by_gen) {
  auto score = [&](size_t i) {
    const EvaluationRecord* r = full.rows[i].last();
    return by_gen ? r->gen : r->perf;
  };
  int rank = 1;
  for (size_t i = 0; i < full.rows.size(); ++i) {
    if (score(i) > score(index) || (score(i) == score(index) && i < index)) ++rank;
  }
  return rank;
}

void RunHalving(const HalvingArgs& args) {
  const StoredTune full = ReadTuneDir(args.full_dir);
  if (full.spec.space.halving.enabled() || !full.result.complete) {
    throw InputError(args.full_dir + ": expected a finished tune of the whole grid (no [halving])");
  }
  if (args.spaces.empty()) throw InputError("halving: give at least one --space with [halving]");
  std::vector<TuneSpec> specs;
  for (const std::string& path : args.spaces) {
    TuneSpec spec = full.spec;
    spec.space = LoadTuneSpace(path, full.config.training);
    if (!(spec.space.axes == full.spec.space.axes) || !spec.space.halving.enabled()) {
      throw InputError(path + ": expected the grid of " + args.full_dir +
                       " with a [halving] schedule");
    }
    specs.push_back(std::move(spec));
  }
  const fs::path store_path = fs::path(args.out) / "experiment.db";
  if (fs::exists(store_path)) throw InputError(args.out + ": already exists; choose another --out");
  fs::create_directories(args.out);
  for (const char* suffix : {"", "-wal"}) {
    const fs::path from = fs::path(args.full_dir) / (std::string("experiment.db") + suffix);
    if (fs::exists(from)) fs::copy_file(from, store_path.string() + suffix);
  }
  ExperimentConfig config = full.config;
  if (args.workers >= 0) config.workers.count = args.workers;
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(store_path.string());
  store->SetMeta("config", ResolvedConfigToml(config));
  const InterruptHandler interrupts;
  WorkerPool pool(config, CurrentExecutable(), store_path.string(),
                  [] { return InterruptHandler::Requested(); });

  const TuneResult& grid = full.result;
  std::string md =
      "Successive halving against the full grid of " + args.full_dir + " (" +
      std::to_string(grid.rows.size()) + " configurations, " + full.config.env +
      "). Cost: seed-episodes trained (and seconds of seed training) as a fraction of the "
      "full grid's; rank: the schedule's winner's place in the full grid by that score.\n\n"
      "| schedule | full-budget trials | cost (seed-episodes) | cost (seconds) | best performer "
      "| same | its f_perf rank | best generalizer | same | its f_gen rank |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  std::string csv =
      "schedule,full_budget_trials,seed_episodes,seed_episodes_fraction,seconds_fraction,"
      "best_perf,same_best_perf,perf_rank,best_gen,same_best_gen,gen_rank\n";
  int same_perf = 0, same_gen = 0;
  for (const TuneSpec& spec : specs) {
    const TuneResult r = Tune(spec, config, *store, &pool).Run();
    int promoted = 0;
    for (const TuneRow& row : r.rows) promoted += row.rungs.back() ? 1 : 0;
    const bool sp = r.best_perf == grid.best_perf, sg = r.best_gen == grid.best_gen;
    same_perf += sp;
    same_gen += sg;
    const double fe =
        static_cast<double>(r.seed_episodes) / static_cast<double>(grid.seed_episodes);
    const double fs_ = r.seconds / grid.seconds;
    const int pr = FullRank(grid, *r.best_perf, false), gr = FullRank(grid, *r.best_gen, true);
    char line[512];
    std::snprintf(line, sizeof line,
                  "| %s | %d | %lld (%.2f) | %.0f (%.2f) | #%zu | %s | %d | #%zu | %s | %d |\n",
                  ScheduleText(spec.space.halving).c_str(), promoted,
                  static_cast<long long>(r.seed_episodes), fe, r.seconds, fs_, *r.best_perf,
                  sp ? "yes" : "no", pr, *r.best_gen, sg ? "yes" : "no", gr);
    md += line;
    std::snprintf(line, sizeof line, "\"%s\",%d,%lld,%.4f,%.4f,%zu,%d,%d,%zu,%d,%d\n",
                  ScheduleText(spec.space.halving).c_str(), promoted,
                  static_cast<long long>(r.seed_episodes), fe, fs_, *r.best_perf, sp, pr,
                  *r.best_gen, sg, gr);
    csv += line;
    // a partial table after each schedule, so a long study shows its results as they come
    std::ofstream(fs::path(args.out) / "halving.md") << md;
    std::ofstream(fs::path(args.out) / "halving.csv") << csv;
  }
  char tail[512];
  std::snprintf(tail, sizeof tail,
                "| full grid | %zu | %lld (1.00) | %.0f (1.00) | #%zu | | 1 | #%zu | | 1 |\n\n"
                "Same best performer in %d of %zu schedules, same best generalizer in %d of %zu.\n",
                grid.rows.size(), static_cast<long long>(grid.seed_episodes), grid.seconds,
                *grid.best_perf, *grid.best_gen, same_perf, specs.size(), same_gen, specs.size());
  md += tail;
  std::ofstream(fs::path(args.out) / "halving.md") << md;
  std::ofstream(fs::path(args.out) / "halving.csv") << csv;
  std::printf("%s\nwrote %s/halving.md and %s/halving.csv\n", md.c_str(), args.out.c_str(),
              args.out.c_str());
}

}  // namespace

void AddHalvingCommand(CLI::App& app) {
  auto args = std::make_shared<HalvingArgs>();
  CLI::App* halving = app.add_subcommand(
      "halving", "compare successive-halving schedules with a finished full-grid tune");
  halving->add_option("full", args->full_dir, "a `metapg tune` directory of the whole grid")
      ->required();
  halving->add_option("--space", args->spaces, "the same grid with a [halving] (repeatable)")
      ->required();
  halving->add_option("--out", args->out, "output directory (a copy of the grid's store)")
      ->required();
  halving->add_option("--workers", args->workers, "worker processes (0: one per core)")
      ->check(CLI::NonNegativeNumber);
  halving->callback([args] { RunHalving(*args); });
}

}  // namespace metapg::cli
