#include "metapg/search/comparison_table.h"

#include <cmath>
#include <cstdio>

#include "metapg/search/objective_set.h"

namespace metapg {
namespace {

// The store keeps the population standard deviation (Eq. 3); the s.e.m. uses the sample one.
double Sem(double population_std, int seeds) {
  return seeds > 1 ? population_std / std::sqrt(static_cast<double>(seeds - 1)) : 0.0;
}

std::string Cell(const std::optional<EvaluationRecord>& record, bool gen) {
  if (!record) return "not run";
  if (IsFailed(record)) return "failed";
  return FormatMeanSem(gen ? GenMeanSem(*record) : PerfMeanSem(*record));
}

std::string SampleCell(const std::optional<EvaluationRecord>& record) {
  if (!record) return "not run";
  if (IsFailed(record)) return "failed";
  return FormatMeanSem(SampleMeanSem(*record));
}

std::string CsvNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6f", value);
  return buffer;
}

// mean,sem,mean,sem for perf and gen; empty fields when not run or failed.
std::string CsvCells(const std::optional<EvaluationRecord>& record) {
  if (!record || IsFailed(record)) return ",,,";
  const MeanSem p = PerfMeanSem(*record), g = GenMeanSem(*record);
  return CsvNumber(p.mean) + "," + CsvNumber(p.sem) + "," + CsvNumber(g.mean) + "," +
         CsvNumber(g.sem);
}

std::string CsvQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string CsvStatus(const std::optional<EvaluationRecord>& record) {
  return record ? std::string(StatusName(record->status)) : "not run";
}

nlohmann::json ScoresJson(const std::optional<EvaluationRecord>& record,
                          const std::string& settings) {
  if (!record) return nullptr;
  if (IsFailed(record)) {
    return {{"settings", settings},   {"f_perf", nullptr},  {"f_gen", nullptr},
            {"seeds", record->seeds}, {"status", "failed"}, {"reason", record->reason}};
  }
  const MeanSem p = PerfMeanSem(*record), g = GenMeanSem(*record);
  return {{"settings", settings},
          {"f_perf", {{"mean", p.mean}, {"sem", p.sem}}},
          {"f_gen", {{"mean", g.mean}, {"sem", g.sem}}},
          {"seeds", record->seeds},
          {"status", StatusName(record->status)}};
}

}  // namespace

MeanSem PerfMeanSem(const EvaluationRecord& r) { return {r.perf_mean, Sem(r.perf_std, r.seeds)}; }
MeanSem GenMeanSem(const EvaluationRecord& r) { return {r.gen_mean, Sem(r.gen_std, r.seeds)}; }
MeanSem SampleMeanSem(const EvaluationRecord& r) {
  return {SampleMeanOf(r), Sem(SampleStdOf(r), r.seeds)};
}

std::string FormatMeanSem(const MeanSem& value) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.3f ± %.3f", value.mean, value.sem);
  return buffer;
}

std::string ScoreTableMarkdown(const std::string& title, const std::vector<ScoreRow>& rows,
                               bool sample) {
  std::string out =
      title + (sample ? "\n\n| algorithm | f_perf | f_gen | f_sample |\n|---|---|---|---|\n"
                      : "\n\n| algorithm | f_perf | f_gen |\n|---|---|---|\n");
  for (const ScoreRow& row : rows) {
    out += "| " + row.label + " | " + Cell(row.validation, false) + " | " +
           Cell(row.validation, true) + " |" +
           (sample ? " " + SampleCell(row.validation) + " |" : "") + "\n";
  }
  return out + ScoreTableFailures(rows).Note();
}

std::string ScoreTableCsv(const std::vector<ScoreRow>& rows, bool sample) {
  std::string out = sample ? "algorithm,f_perf_mean,f_perf_sem,f_gen_mean,f_gen_sem,f_sample_mean,"
                             "f_sample_sem,status\n"
                           : "algorithm,f_perf_mean,f_perf_sem,f_gen_mean,f_gen_sem,status\n";
  for (const ScoreRow& row : rows) {
    std::string sample_cells;
    if (sample) {
      const std::optional<EvaluationRecord>& r = row.validation;
      if (!r || IsFailed(r)) {
        sample_cells = ",,";
      } else {
        const MeanSem m = SampleMeanSem(*r);
        sample_cells = "," + CsvNumber(m.mean) + "," + CsvNumber(m.sem);
      }
    }
    out += CsvQuoted(row.label) + "," + CsvCells(row.validation) + sample_cells + "," +
           CsvStatus(row.validation) + "\n";
  }
  return out;
}

FailureTally ScoreTableFailures(const std::vector<ScoreRow>& rows) {
  FailureTally tally;
  for (const ScoreRow& row : rows) tally.Add(row.label, row.validation);
  return tally;
}

std::string TransferTableMarkdown(const std::string& env, const std::vector<TransferRow>& rows) {
  std::string out = "Evaluation and tuning environment: " + env +
                    "\n\n| algorithm | best performance: f_perf | f_gen | best "
                    "generalizability: f_perf | f_gen |\n|---|---|---|---|---|\n";
  for (const TransferRow& row : rows) {
    out += "| " + row.label + " | " + Cell(row.best_perf, false) + " | " +
           Cell(row.best_perf, true) + " | " + Cell(row.best_gen, false) + " | " +
           Cell(row.best_gen, true) + " |\n";
  }
  out += "\nConfigurations:\n\n";
  for (const TransferRow& row : rows) {
    out += "- " + row.label + ": best performance `" + row.best_perf_settings +
           "`; best generalizability `" + row.best_gen_settings + "`\n";
  }
  return out + TransferTableFailures(rows).Note();
}

std::string TransferTableCsv(const std::string& env, const std::vector<TransferRow>& rows) {
  std::string out =
      "env,algorithm,perf_config_f_perf_mean,perf_config_f_perf_sem,perf_config_f_gen_mean,"
      "perf_config_f_gen_sem,gen_config_f_perf_mean,gen_config_f_perf_sem,gen_config_f_gen_mean,"
      "gen_config_f_gen_sem,perf_config,gen_config,perf_config_status,gen_config_status\n";
  for (const TransferRow& row : rows) {
    out += CsvQuoted(env) + "," + CsvQuoted(row.label) + "," + CsvCells(row.best_perf) + "," +
           CsvCells(row.best_gen) + "," + CsvQuoted(row.best_perf_settings) + "," +
           CsvQuoted(row.best_gen_settings) + "," + CsvStatus(row.best_perf) + "," +
           CsvStatus(row.best_gen) + "\n";
  }
  return out;
}

nlohmann::json TransferTableJson(const std::string& env, const std::vector<TransferRow>& rows) {
  nlohmann::json list = nlohmann::json::array();
  for (const TransferRow& row : rows) {
    list.push_back({{"algorithm", row.label},
                    {"best_performance", ScoresJson(row.best_perf, row.best_perf_settings)},
                    {"best_generalizability", ScoresJson(row.best_gen, row.best_gen_settings)}});
  }
  return {{"env", env}, {"rows", list}};
}

FailureTally TransferTableFailures(const std::vector<TransferRow>& rows) {
  FailureTally tally;
  for (const TransferRow& row : rows) {
    tally.Add(row.label + ", best performance", row.best_perf);
    // one configuration best at both: one evaluation in two cells
    const bool same = row.best_perf && row.best_gen && row.best_perf->id != 0 &&
                      row.best_perf->id == row.best_gen->id;
    if (!same) tally.Add(row.label + ", best generalizability", row.best_gen);
    tally.Merge(row.label + ", ", row.trials);
  }
  return tally;
}

}  // namespace metapg
