#pragma once

// The paper's comparison tables from meta-validation results: f_perf and f_gen as the mean
// ± standard error of the mean over the validation seeds (Eq. 1 and 2, not the
// stability-adjusted Eq. 3). Table 1/4-6 layout: one row per algorithm. Table 8-10 layout:
// one row per algorithm tuned on a target environment, with the best-performance and the
// best-generalizability configurations side by side. Markdown, CSV and JSON. A failed
// evaluation's cells read "failed", never a score (failed_evaluations.h): empty numbers and
// the status in CSV, null scores with the reason in JSON.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "metapg/search/failed_evaluations.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

struct MeanSem {
  double mean = 0.0;
  double sem = 0.0;  // sample standard deviation / sqrt(n); 0 for one seed
};
MeanSem PerfMeanSem(const EvaluationRecord& record);
MeanSem GenMeanSem(const EvaluationRecord& record);
// f_sample's, from the record's result JSON (objective_set.h); 0 ± 0 when it records none.
MeanSem SampleMeanSem(const EvaluationRecord& record);
std::string FormatMeanSem(const MeanSem& value);  // "0.879 ± 0.022"

struct ScoreRow {
  std::string label;
  std::optional<EvaluationRecord> validation;  // missing: "not run"
};
// | algorithm | f_perf | f_gen |, a title line first, the failures' note last; `sample` adds an
// f_sample column (a three-objective run's tables).
std::string ScoreTableMarkdown(const std::string& title, const std::vector<ScoreRow>& rows,
                               bool sample = false);
// a status column last; `sample` adds f_sample_mean,f_sample_sem before it
std::string ScoreTableCsv(const std::vector<ScoreRow>& rows, bool sample = false);
FailureTally ScoreTableFailures(const std::vector<ScoreRow>& rows);

struct TransferRow {
  std::string label;
  std::optional<EvaluationRecord> best_perf, best_gen;  // validation of each configuration
  std::string best_perf_settings, best_gen_settings;    // ConfigurationText
  FailureTally trials;  // the tune's training trials, which chose the two configurations
};
// The failures' note comes after the table; CSV has both configurations' status last.
std::string TransferTableMarkdown(const std::string& env, const std::vector<TransferRow>& rows);
std::string TransferTableCsv(const std::string& env, const std::vector<TransferRow>& rows);
nlohmann::json TransferTableJson(const std::string& env, const std::vector<TransferRow>& rows);
// The validations in the cells and every tune's failed trials.
FailureTally TransferTableFailures(const std::vector<TransferRow>& rows);

}  // namespace metapg
