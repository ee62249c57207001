// metapg transfer: the best performer and best generalizer of finished evolution runs, each
// tuned on a target environment beside tuned SAC (App. G.8), in the layout of Tables 8-10.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "apps/metapg/commands.h"
#include "metapg/core/error.h"
#include "metapg/search/algorithm_source.h"
#include "metapg/search/comparison_table.h"
#include "metapg/search/interrupt.h"
#include "metapg/search/tune_session.h"

namespace metapg::cli {
namespace {

namespace fs = std::filesystem;

struct TransferArgs {
  std::vector<std::string> runs;
  TuneBaseArgs base;
  std::string space_path;
  std::string out;
  bool no_sac = false;
};

struct Entry {
  std::string label;
  std::string dir;  // under --out
  Algorithm algorithm;
};

void RunTransfer(const TransferArgs& args) {
  if (args.out.empty()) throw InputError("transfer: give --out DIR");
  const ExperimentConfig config = TuneBaseConfig(args.base);
  const TuneSpace space =
      args.space_path.empty() ? Table7Space() : LoadTuneSpace(args.space_path, config.training);
  std::vector<Entry> entries;
  for (const std::string& run : args.runs) {
    const RunResults results = ReadRunResults(run);
    const std::string name = fs::path(run).filename().empty()
                                 ? fs::path(run).parent_path().filename().string()
                                 : fs::path(run).filename().string();
    const ParetoEntry& perf = BestPerformer(results.entries);
    const ParetoEntry& gen = BestGeneralizer(results.entries);
    const std::string env = results.config.env;
    if (perf.functional_hash == gen.functional_hash) {
      entries.push_back(
          {env + " Perf. = Gen. (" + name + ")", name + "-perf", ResolveAlgorithm(run + "@perf")});
    } else {
      entries.push_back(
          {env + " Perf. (" + name + ")", name + "-perf", ResolveAlgorithm(run + "@perf")});
      entries.push_back(
          {env + " Gen. (" + name + ")", name + "-gen", ResolveAlgorithm(run + "@gen")});
    }
  }
  if (!args.no_sac) entries.push_back({"SAC (tuned)", "sac", ResolveAlgorithm("sac")});
  if (entries.empty()) throw InputError("transfer: give at least one RUN_DIR, or keep SAC");

  std::vector<TransferRow> rows;
  for (const Entry& entry : entries) {
    const TuneSpec spec{entry.algorithm.name, entry.algorithm.graph_json,
                        entry.algorithm.graph_hash, space};
    const std::string dir = (fs::path(args.out) / entry.dir).string();
    TuneResult result;
    try {
      // rerunning the same command resumes every tune it started
      result = RunTuneSession(dir, spec, config, {.resume = true});
    } catch (const Interrupted& e) {
      throw Interrupted(
          "interrupted: " + std::string(e.what()) + "; rerun the same command to resume",
          e.requeued());
    }
    TransferRow row{entry.label, result.best_perf_validation, result.best_gen_validation, "", ""};
    row.best_perf_settings = ConfigurationText(result.rows[*result.best_perf].settings);
    row.best_gen_settings = ConfigurationText(result.rows[*result.best_gen].settings);
    rows.push_back(std::move(row));
  }
  const std::string markdown = TransferTableMarkdown(config.env, rows);
  std::ofstream(fs::path(args.out) / "transfer.md") << markdown;
  std::ofstream(fs::path(args.out) / "transfer.csv") << TransferTableCsv(config.env, rows);
  std::ofstream(fs::path(args.out) / "transfer.json")
      << TransferTableJson(config.env, rows).dump(2) << "\n";
  std::printf("\n%s\nwrote %s/transfer.md, transfer.csv and transfer.json\n", markdown.c_str(),
              args.out.c_str());
}

}  // namespace

void AddTransferCommand(CLI::App& app) {
  auto args = std::make_shared<TransferArgs>();
  CLI::App* transfer = app.add_subcommand(
      "transfer", "tune runs' best performer and generalizer (and SAC) on a target environment");
  transfer->add_option("runs", args->runs, "finished evolution runs (their output directories)");
  transfer->add_option("--config", args->base.config_path,
                       "experiment file of the target: env, preset, [training], validation seeds");
  transfer->add_option("--env", args->base.env, "target environment (instead of --config)");
  transfer->add_option("--preset", args->base.preset, "with --env: paper or quick (default quick)");
  transfer->add_option("--set", args->base.sets, "KEY=VALUE training setting (repeatable)");
  transfer->add_option("--space", args->space_path, "search space (TOML); default Table 7");
  transfer->add_option("--out", args->out, "output directory (one tune per algorithm inside)")
      ->required();
  transfer->add_option("--workers", args->base.workers, "worker processes (0: one per core)")
      ->check(CLI::NonNegativeNumber);
  transfer->add_flag("--no-sac", args->no_sac, "leave tuned SAC out");
  transfer->callback([args] { RunTransfer(*args); });
}

}  // namespace metapg::cli
