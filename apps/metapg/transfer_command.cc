// metapg transfer: the best performer and best generalizer of finished evolution runs, each
// tuned on a target environment beside tuned SAC (App. G.8), in the layout of Tables 8-10.

#include <toml++/toml.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "apps/metapg/commands.h"
#include "metapg/core/error.h"
#include "metapg/search/algorithm_source.h"
#include "metapg/search/comparison_table.h"
#include "metapg/search/failed_evaluations.h"
#include "metapg/search/interrupt.h"
#include "metapg/search/tune_output.h"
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
  std::string plan;  // a TOML file listing runs and targets, instead of the above
};

struct Entry {
  std::string label;
  std::string dir;  // under --out
  Algorithm algorithm;
};

// The tuned baseline beside the runs (BaselineAlgorithm): SAC on the paper's tasks (Tables 8-10).
Entry Baseline(const ExperimentConfig& config) {
  const std::string name = BaselineAlgorithm(config);
  const std::string label = name == "sac" ? "SAC" : name == "sac_discrete" ? "discrete SAC" : "PPO";
  return {label + " (tuned)", name, ResolveAlgorithm(name)};
}

// Returns the failures behind the table it printed.
FailureTally RunOneTarget(const TransferArgs& args) {
  const ExperimentConfig config = TuneBaseConfig(args.base);
  const TuneSpace space = args.space_path.empty() ? DefaultTuneSpace(config.training.train.trainer)
                                                  : LoadTuneSpace(args.space_path, config.training);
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
  if (!args.no_sac) entries.push_back(Baseline(config));
  if (entries.empty()) {
    throw InputError("transfer: give at least one RUN_DIR, or keep the tuned baseline");
  }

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
    TransferRow row{entry.label,
                    result.best_perf_validation,
                    result.best_gen_validation,
                    ConfigurationText(result.rows[*result.best_perf].settings),
                    ConfigurationText(result.rows[*result.best_gen].settings),
                    TuneTrialFailures(result)};
    rows.push_back(std::move(row));
  }
  const std::string markdown = TransferTableMarkdown(config.env, rows);
  std::ofstream(fs::path(args.out) / "transfer.md") << markdown;
  std::ofstream(fs::path(args.out) / "transfer.csv") << TransferTableCsv(config.env, rows);
  std::ofstream(fs::path(args.out) / "transfer.json")
      << TransferTableJson(config.env, rows).dump(2) << "\n";
  std::printf("\n%s\nwrote %s/transfer.md, transfer.csv and transfer.json\n", markdown.c_str(),
              args.out.c_str());
  return TransferTableFailures(rows);
}

[[noreturn]] void PlanError(const std::string& file, const toml::source_region& at,
                            const std::string& field, const std::string& message) {
  std::string where = file;
  if (at.begin.line > 0) {
    where += ":" + std::to_string(at.begin.line) + ":" + std::to_string(at.begin.column);
  }
  throw InputError(where + ": " + field + ": " + message);
}

std::string PlanString(const std::string& file, const toml::table& table, const std::string& field,
                       const std::string& key) {
  const toml::node* node = table.get(key);
  if (!node) return "";
  const std::optional<std::string> value = node->value<std::string>();
  if (!value) PlanError(file, node->source(), field + "." + key, "expected a string");
  return *value;
}

// A plan: runs = [...], sac = true|false, then [[target]] tables with config (or env and
// preset), optional space and name; each target is tuned in DIR/<name> (default: its env).
FailureTally RunPlan(const TransferArgs& args) {
  toml::table root;
  try {
    root = toml::parse_file(args.plan);
  } catch (const toml::parse_error& e) {
    PlanError(args.plan, e.source(), "plan", "TOML syntax error: " + std::string(e.description()));
  }
  std::vector<std::string> runs;
  bool sac = true;
  const toml::array* targets = nullptr;
  for (const auto& [key, node] : root) {
    if (key == "runs") {
      const toml::array* list = node.as_array();
      if (!list) PlanError(args.plan, node.source(), "runs", "expected an array of directories");
      for (const toml::node& run : *list) {
        const std::optional<std::string> dir = run.value<std::string>();
        if (!dir) PlanError(args.plan, run.source(), "runs", "expected a directory (a string)");
        runs.push_back(*dir);
      }
    } else if (key == "sac") {
      const std::optional<bool> value = node.value<bool>();
      if (!value) PlanError(args.plan, node.source(), "sac", "expected true or false");
      sac = *value;
    } else if (key == "target") {
      targets = node.as_array();
      if (!targets) PlanError(args.plan, node.source(), "target", "expected [[target]] tables");
    } else {
      PlanError(args.plan, key.source(), std::string(key.str()),
                "unknown key; expected runs, sac or [[target]]");
    }
  }
  if (!targets || targets->empty()) {
    PlanError(args.plan, {}, "target", "missing; expected at least one [[target]]");
  }
  FailureTally failures;  // every target runs; the failures are told at the end
  for (size_t i = 0; i < targets->size(); ++i) {
    const std::string field = "target[" + std::to_string(i) + "]";
    const toml::table* table = (*targets)[i].as_table();
    if (!table) PlanError(args.plan, (*targets)[i].source(), field, "expected a table");
    for (const auto& [key, node] : *table) {
      if (key != "config" && key != "env" && key != "preset" && key != "space" && key != "name") {
        PlanError(args.plan, key.source(), field + "." + std::string(key.str()),
                  "unknown key; expected config, env, preset, space or name");
      }
    }
    TransferArgs one = args;
    one.runs = runs;
    one.no_sac = args.no_sac || !sac;
    one.base.config_path = PlanString(args.plan, *table, field, "config");
    one.base.env = PlanString(args.plan, *table, field, "env");
    if (const std::string preset = PlanString(args.plan, *table, field, "preset");
        !preset.empty()) {
      one.base.preset = preset;
    }
    one.space_path = PlanString(args.plan, *table, field, "space");
    std::string name = PlanString(args.plan, *table, field, "name");
    if (name.empty()) name = TuneBaseConfig(one.base).env;
    one.out = (fs::path(args.out) / name).string();
    failures.Merge(name + ": ", RunOneTarget(one));
  }
  return failures;
}

void RunTransfer(const TransferArgs& args) {
  if (args.out.empty()) throw InputError("transfer: give --out DIR");
  if (args.plan.empty()) {
    ThrowIfFailed(RunOneTarget(args), "transfer table " + args.out + "/transfer.md");
    return;
  }
  if (!args.runs.empty() || !args.base.config_path.empty() || !args.base.env.empty()) {
    throw InputError("transfer --plan: the plan names the runs and targets; give only --out");
  }
  ThrowIfFailed(RunPlan(args), "transfer tables under " + args.out);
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
  transfer->add_flag("--no-sac", args->no_sac,
                     "leave the tuned baseline out (SAC; discrete SAC, or PPO on the on-policy "
                     "family)");
  transfer->add_option("--plan", args->plan,
                       "TOML listing runs = [...] and [[target]] tables (config or env, "
                       "space, name), one transfer table per target under --out");
  transfer->callback([args] { RunTransfer(*args); });
}

}  // namespace metapg::cli
