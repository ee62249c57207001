#include "metapg/search/tune_output.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "metapg/core/error.h"
#include "metapg/search/comparison_table.h"
#include "metapg/search/evaluate_job.h"
#include "metapg/search/stored_data.h"
#include "metapg/store/damaged_store.h"

namespace metapg {
namespace {

std::string Fixed(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f", value);
  return buffer;
}

std::string BudgetText(const TrialBudget& b) {
  return std::to_string(b.episodes) + " episodes x " + std::to_string(b.seeds) + " seeds";
}

// Rows by the highest rung reached, then training f_perf, then index.
std::vector<const TuneRow*> RankedRows(const TuneResult& result) {
  std::vector<const TuneRow*> rows;
  for (const TuneRow& row : result.rows) rows.push_back(&row);
  std::stable_sort(rows.begin(), rows.end(), [](const TuneRow* a, const TuneRow* b) {
    if (a->reached() != b->reached()) return a->reached() > b->reached();
    const double pa = a->last() ? a->last()->perf : -1, pb = b->last() ? b->last()->perf : -1;
    return pa > pb;
  });
  return rows;
}

std::string Winner(const char* title, const std::optional<size_t>& index,
                   const std::optional<EvaluationRecord>& validation, const TuneResult& result) {
  if (!index) return std::string(title) + ": not known yet\n";
  const TuneRow& row = result.rows[*index];
  std::string out = std::string(title) + ": #" + std::to_string(row.index) + " " +
                    ConfigurationText(row.settings);
  if (row.last()->status == EvaluationStatus::kFailed) {
    out += "\n  meta-training  failed: " + row.last()->reason + "\n";
  } else {
    out += "\n  meta-training  f_perf " + Fixed(row.last()->perf) + "  f_gen " +
           Fixed(row.last()->gen) + " (stability-adjusted)\n";
  }
  if (IsFailed(validation)) {
    out += "  meta-validation failed: " + validation->reason + "\n";
  } else if (validation) {
    out += "  meta-validation f_perf " + FormatMeanSem(PerfMeanSem(*validation)) + "  f_gen " +
           FormatMeanSem(GenMeanSem(*validation)) + " (mean ± s.e.m. over " +
           std::to_string(validation->seeds) + " seeds)\n";
  } else {
    out += "  meta-validation: not run yet\n";
  }
  return out;
}

nlohmann::json RecordJson(const EvaluationRecord& r) {
  if (r.status == EvaluationStatus::kFailed) {  // no scores: the stored ones are placeholders
    return {{"status", "failed"}, {"reason", r.reason}, {"seeds", r.seeds}, {"seconds", r.seconds}};
  }
  return {{"status", StatusName(r.status)}, {"perf", r.perf},         {"gen", r.gen},
          {"perf_mean", r.perf_mean},       {"perf_std", r.perf_std}, {"gen_mean", r.gen_mean},
          {"gen_std", r.gen_std},           {"seeds", r.seeds},       {"seconds", r.seconds}};
}

}  // namespace

std::string FormatTuneTable(const TuneResult& result) {
  std::string out = "rungs:";
  for (size_t r = 0; r < result.budgets.size(); ++r) {
    out += " " + std::to_string(r) + " = " + BudgetText(result.budgets[r]) + ";";
  }
  out += "\n  #  rung  f_perf  f_gen   perf_mean±std    gen_mean±std     status         settings\n";
  for (const TuneRow* row : RankedRows(result)) {
    const EvaluationRecord* r = row->last();
    char line[512];
    if (r && r->status == EvaluationStatus::kFailed) {
      std::snprintf(line, sizeof line, "%3zu  %4d  %-44s  %-13s  %s\n", row->index, row->reached(),
                    "no score", "failed", ConfigurationText(row->settings).c_str());
    } else if (r) {
      std::snprintf(line, sizeof line, "%3zu  %4d  %.4f  %.4f  %.4f±%.4f  %.4f±%.4f  %-13s  %s\n",
                    row->index, row->reached(), r->perf, r->gen, r->perf_mean, r->perf_std,
                    r->gen_mean, r->gen_std, std::string(StatusName(r->status)).c_str(),
                    ConfigurationText(row->settings).c_str());
    } else {
      std::snprintf(line, sizeof line,
                    "%3zu     -  not scored yet                                 "
                    "             %s\n",
                    row->index, ConfigurationText(row->settings).c_str());
    }
    out += line;
  }
  return out;
}

std::string FormatTuneSummary(const TuneResult& result) {
  return Winner("best performer", result.best_perf, result.best_perf_validation, result) +
         Winner("best generalizer", result.best_gen, result.best_gen_validation, result) +
         "training done: " + std::to_string(result.seed_episodes) + " seed-episodes, " +
         Fixed(result.seconds) + " s of seed training\n" + TuneFailures(result).Note();
}

FailureTally TuneTrialFailures(const TuneResult& result) {
  FailureTally tally;
  for (const TuneRow& row : result.rows) {
    for (size_t r = 0; r < row.rungs.size(); ++r) {
      tally.Add("trial #" + std::to_string(row.index) + " at rung " + std::to_string(r),
                row.rungs[r]);
    }
  }
  return tally;
}

FailureTally TuneFailures(const TuneResult& result) {
  FailureTally tally = TuneTrialFailures(result);
  tally.Add("the best performer's validation", result.best_perf_validation);
  if (!result.best_gen_validation || !result.best_perf_validation ||
      result.best_gen_validation->id != result.best_perf_validation->id) {
    tally.Add("the best generalizer's validation", result.best_gen_validation);
  }
  return tally;
}

std::string TuneTableCsv(const TuneResult& result) {
  std::string out = "index,rung,episodes,seeds,status,perf,gen,perf_mean,perf_std,gen_mean,gen_std";
  if (!result.rows.empty()) {
    for (const auto& [key, value] : result.rows.front().settings) out += "," + key;
  }
  out += "\n";
  for (const TuneRow& row : result.rows) {
    const EvaluationRecord* r = row.last();
    out += std::to_string(row.index) + "," + std::to_string(row.reached()) + ",";
    if (r && r->status == EvaluationStatus::kFailed) {
      const TrialBudget& b = result.budgets[static_cast<size_t>(row.reached())];
      out += std::to_string(b.episodes) + "," + std::to_string(b.seeds) + ",failed,,,,,,";
    } else if (r) {
      const TrialBudget& b = result.budgets[static_cast<size_t>(row.reached())];
      out += std::to_string(b.episodes) + "," + std::to_string(b.seeds) + "," +
             std::string(StatusName(r->status)) + "," + Fixed(r->perf) + "," + Fixed(r->gen) + "," +
             Fixed(r->perf_mean) + "," + Fixed(r->perf_std) + "," + Fixed(r->gen_mean) + "," +
             Fixed(r->gen_std);
    } else {
      out += ",,,,,,,,";
    }
    for (const auto& [key, value] : row.settings) out += "," + value;
    out += "\n";
  }
  return out;
}

nlohmann::json TuneResultToJson(const TuneResult& result, const TuneSpec& spec,
                                const ExperimentConfig& config) {
  nlohmann::json rows = nlohmann::json::array();
  for (const TuneRow& row : result.rows) {
    nlohmann::json settings = nlohmann::json::object();
    for (const auto& [key, value] : row.settings) settings[key] = value;
    nlohmann::json rungs = nlohmann::json::array();
    for (const auto& r : row.rungs) rungs.push_back(r ? RecordJson(*r) : nlohmann::json(nullptr));
    rows.push_back({{"index", row.index}, {"settings", settings}, {"rungs", rungs}});
  }
  nlohmann::json budgets = nlohmann::json::array();
  for (const TrialBudget& b : result.budgets) {
    budgets.push_back({{"episodes", b.episodes}, {"seeds", b.seeds}});
  }
  auto winner = [&](const std::optional<size_t>& index,
                    const std::optional<EvaluationRecord>& validation) -> nlohmann::json {
    if (!index) return nullptr;
    nlohmann::json settings = nlohmann::json::object();
    for (const auto& [key, value] : result.rows[*index].settings) settings[key] = value;
    return {{"index", *index},
            {"settings", settings},
            {"train", RecordJson(*result.rows[*index].last())},
            {"validation", validation ? RecordJson(*validation) : nlohmann::json(nullptr)}};
  };
  return {{"algorithm", spec.algorithm},
          {"graph_hash", spec.graph_hash},
          {"env", config.env},
          {"preset", config.preset},
          {"complete", result.complete},
          {"budgets", budgets},
          {"seed_episodes", result.seed_episodes},
          {"seconds", result.seconds},
          {"best_performer", winner(result.best_perf, result.best_perf_validation)},
          {"best_generalizer", winner(result.best_gen, result.best_gen_validation)},
          {"configurations", rows}};
}

void WriteTuneResults(const std::string& dir, const TuneResult& result, const TuneSpec& spec,
                      const ExperimentConfig& config) {
  const std::filesystem::path base(dir);
  std::ofstream(base / "tune.json") << TuneResultToJson(result, spec, config).dump(2) << "\n";
  std::ofstream(base / "tune.csv") << TuneTableCsv(result);
}

bool IsTuneStore(ExperimentStore& store) {
  return store.GetMeta(kExperimentKindKey) == std::optional<std::string>(kTuneKind);
}

TuneSpec LoadStoredTuneSpec(ExperimentStore& store) {
  const std::optional<std::string> text = store.GetMeta(kTuneSpecKey);
  if (!text) throw DamagedStoreError(store.path(), "a tune store without its tune spec");
  try {
    return TuneSpecFromJson(ParseStoredJson(store, *text, "the tune spec"));
  } catch (const nlohmann::json::exception& e) {
    throw DamagedStoreError(store.path(), std::string("the tune spec: ") + e.what());
  }
}

StoredTune ReadTuneDir(const std::string& dir) {
  const std::filesystem::path path = std::filesystem::path(dir) / "experiment.db";
  if (!std::filesystem::exists(path)) throw InputError(path.string() + ": no tune here");
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(path.string());
  if (!IsTuneStore(*store)) {
    throw InputError(dir + ": holds an evolution run, not a tune (made by metapg tune)");
  }
  StoredTune stored;
  stored.config = LoadStoredConfig(*store);
  stored.spec = LoadStoredTuneSpec(*store);
  stored.result = Tune(stored.spec, stored.config, *store, nullptr).Read();
  return stored;
}

}  // namespace metapg
