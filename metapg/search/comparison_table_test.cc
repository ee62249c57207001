#include "metapg/search/comparison_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace metapg {
namespace {

EvaluationRecord Record(double perf_mean, double perf_std, double gen_mean, double gen_std,
                        int seeds) {
  EvaluationRecord r;
  r.perf_mean = perf_mean;
  r.perf_std = perf_std;
  r.gen_mean = gen_mean;
  r.gen_std = gen_std;
  r.seeds = seeds;
  r.phase = EvaluationPhase::kValidate;
  return r;
}

TEST(ComparisonTableTest, StandardErrorUsesTheSampleStandardDeviation) {
  // scores 0.8, 0.9, 1.0: population std sqrt(2/3)·0.1, sample std 0.1, s.e.m. 0.1/sqrt(3)
  const EvaluationRecord r = Record(0.9, 0.1 * std::sqrt(2.0 / 3.0), 0.5, 0.0, 3);
  EXPECT_NEAR(PerfMeanSem(r).sem, 0.1 / std::sqrt(3.0), 1e-12);
  EXPECT_DOUBLE_EQ(PerfMeanSem(r).mean, 0.9);
  EXPECT_EQ(GenMeanSem(r).sem, 0.0);
  EXPECT_EQ(PerfMeanSem(Record(0.5, 0.2, 0, 0, 1)).sem, 0.0);  // one seed: no spread known
  EXPECT_EQ(FormatMeanSem({0.87949, 0.0216}), "0.879 ± 0.022");
}

TEST(ComparisonTableTest, TablesHaveOneRowPerAlgorithmAndSayWhatDidNotRun) {
  const std::vector<ScoreRow> rows = {{"Pareto 1: Best performer", Record(0.887, 0, 0.36, 0, 1)},
                                      {"SAC HPT Perf", std::nullopt}};
  const std::string md = ScoreTableMarkdown("Pendulum", rows);
  EXPECT_NE(md.find("| Pareto 1: Best performer | 0.887 ± 0.000 | 0.360 ± 0.000 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| SAC HPT Perf | not run | not run |"), std::string::npos);
  EXPECT_EQ(ScoreTableCsv(rows),
            "algorithm,f_perf_mean,f_perf_sem,f_gen_mean,f_gen_sem,status\n"
            "\"Pareto 1: Best performer\",0.887000,0.000000,0.360000,0.000000,ok\n"
            "\"SAC HPT Perf\",,,,,not run\n");
  EXPECT_EQ(md.find("Failed"), std::string::npos);

  const std::vector<TransferRow> transfer = {
      {"Pendulum Perf.", Record(0.8, 0, 0.4, 0, 1), Record(0.7, 0, 0.5, 0, 1), "a=1", "a=2", {}},
      {"SAC (tuned)", std::nullopt, std::nullopt, "", "", {}}};
  const std::string tmd = TransferTableMarkdown("cartpole_swingup", transfer);
  EXPECT_NE(tmd.find("| Pendulum Perf. | 0.800 ± 0.000 | 0.400 ± 0.000 | 0.700 ± 0.000 | "
                     "0.500 ± 0.000 |"),
            std::string::npos)
      << tmd;
  const std::string csv = TransferTableCsv("cartpole_swingup", transfer);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  const nlohmann::json json = TransferTableJson("cartpole_swingup", transfer);
  EXPECT_EQ(json["rows"][0]["best_generalizability"]["f_gen"]["mean"], 0.5);
  EXPECT_EQ(json["rows"][0]["best_performance"]["settings"], "a=1");
  EXPECT_TRUE(json["rows"][1]["best_performance"].is_null());
  EXPECT_EQ(TransferTableFailures(transfer).failed(), 0);
  EXPECT_EQ(TransferTableFailures(transfer).evaluations(), 2);
}

EvaluationRecord Failed(const std::string& reason, int64_t id) {
  EvaluationRecord r;  // what the store keeps for a failed job: the minimum fitness, zeros
  r.status = EvaluationStatus::kFailed;
  r.reason = reason;
  r.seeds = 3;
  r.phase = EvaluationPhase::kValidate;
  r.id = id;
  return r;
}

// The transfer: both validations failed (out of memory), and the table said
// 0.000 ± 0.000 in every cell and the command exited 0.
TEST(ComparisonTableTest, FailedEvaluationsAreMarkedNeverScored) {
  const std::vector<ScoreRow> rows = {{"Pareto 1", Record(0.8, 0, 0.4, 0, 1)},
                                      {"warm-start SAC", Failed("out of memory (limit 2048 MB, "
                                                                "resident 2101 MB)",
                                                                7)},
                                      {"SAC HPT Perf", Failed("worker process died", 8)},
                                      {"SAC HPT Gen", std::nullopt}};
  const std::string md = ScoreTableMarkdown("Pendulum", rows);
  EXPECT_NE(md.find("| warm-start SAC | failed | failed |"), std::string::npos) << md;
  EXPECT_EQ(md.find("0.000 ± 0.000"), std::string::npos) << md;
  EXPECT_NE(md.find("\nFailed: 2 of 3 evaluations failed; the first, warm-start SAC: out of "
                    "memory (limit 2048 MB, resident 2101 MB)."),
            std::string::npos)
      << md;
  EXPECT_NE(ScoreTableCsv(rows).find("\"warm-start SAC\",,,,,failed\n"), std::string::npos);
  const FailureTally tally = ScoreTableFailures(rows);
  EXPECT_EQ(tally.failed(), 2);
  EXPECT_EQ(tally.evaluations(), 3);
  try {
    ThrowIfFailed(tally, "runs/x --tables");
    ADD_FAILURE() << "no error for a table with failed cells";
  } catch (const FailedEvaluationsError& e) {
    EXPECT_EQ(std::string(e.what()),
              "runs/x --tables: 2 of 3 evaluations failed; the first, warm-start SAC: out of "
              "memory (limit 2048 MB, resident 2101 MB)");
  }
  EXPECT_NO_THROW(ThrowIfFailed(ScoreTableFailures({rows[0], rows[3]}), "fine"));

  const EvaluationRecord oom = Failed("MuJoCo error: Could not allocate memory", 9);
  TransferRow sac{"SAC (tuned)", oom, oom, "a=1", "a=1", {}};
  FailureTally trials;
  trials.Add("trial #2 at rung 0", Failed("evaluation exceeded the time limit", 3));
  trials.Add("trial #3 at rung 0", Record(0.5, 0, 0.5, 0, 2));
  sac.trials = trials;
  const std::vector<TransferRow> transfer = {
      {"Pendulum Perf.", Record(0.8, 0, 0.4, 0, 1), Record(0.7, 0, 0.5, 0, 1), "a=1", "a=2", {}},
      sac};
  const std::string tmd = TransferTableMarkdown("cartpole_swingup", transfer);
  EXPECT_NE(tmd.find("| SAC (tuned) | failed | failed | failed | failed |"), std::string::npos)
      << tmd;
  EXPECT_EQ(tmd.find("0.000 ± 0.000"), std::string::npos) << tmd;
  // the two cells of one configuration are one evaluation, counted once
  EXPECT_NE(tmd.find("Failed: 2 of 5 evaluations failed; the first, SAC (tuned), best "
                     "performance: MuJoCo error: Could not allocate memory."),
            std::string::npos)
      << tmd;
  const std::string csv = TransferTableCsv("cartpole_swingup", transfer);
  EXPECT_NE(csv.find("\"SAC (tuned)\",,,,,,,,,\"a=1\",\"a=1\",failed,failed\n"), std::string::npos)
      << csv;
  const nlohmann::json json = TransferTableJson("cartpole_swingup", transfer);
  EXPECT_EQ(json["rows"][1]["best_performance"]["status"], "failed");
  EXPECT_TRUE(json["rows"][1]["best_performance"]["f_perf"].is_null());
  EXPECT_EQ(json["rows"][1]["best_performance"]["reason"],
            "MuJoCo error: Could not allocate memory");
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

// A three-objective run's tables: an f_sample column from the result JSON, mean ± s.e.m.
TEST(ComparisonTableTest, AThreeObjectiveTableHasAnFSampleColumn) {
  EvaluationRecord r;
  r.perf_mean = 0.9;
  r.gen_mean = 0.5;
  r.seeds = 3;
  r.phase = EvaluationPhase::kValidate;
  // population std sqrt(2/3)·0.1 over 3 seeds: s.e.m. 0.1/sqrt(3)
  r.result_json =
      nlohmann::json{
          {"fitness",
           {{"sample", 0.6}, {"sample_mean", 0.7}, {"sample_std", 0.1 * std::sqrt(2.0 / 3.0)}}}}
          .dump();
  EXPECT_NEAR(SampleMeanSem(r).sem, 0.1 / std::sqrt(3.0), 1e-12);
  EXPECT_DOUBLE_EQ(SampleMeanSem(r).mean, 0.7);
  const std::vector<ScoreRow> rows = {{"Pareto 1", r}, {"SAC HPT Perf", std::nullopt}};
  const std::string md = ScoreTableMarkdown("Pendulum", rows, /*sample=*/true);
  EXPECT_NE(md.find("| algorithm | f_perf | f_gen | f_sample |\n|---|---|---|---|\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| Pareto 1 | 0.900 ± 0.000 | 0.500 ± 0.000 | 0.700 ± 0.058 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| SAC HPT Perf | not run | not run | not run |"), std::string::npos) << md;
  EXPECT_EQ(ScoreTableCsv(rows, /*sample=*/true),
            "algorithm,f_perf_mean,f_perf_sem,f_gen_mean,f_gen_sem,f_sample_mean,f_sample_sem,"
            "status\n"
            "\"Pareto 1\",0.900000,0.000000,0.500000,0.000000,0.700000,0.057735,ok\n"
            "\"SAC HPT Perf\",,,,,,,not run\n");
  // two objectives: the tables as before
  EXPECT_EQ(ScoreTableMarkdown("Pendulum", rows), ScoreTableMarkdown("Pendulum", rows, false));
  EXPECT_EQ(ScoreTableMarkdown("Pendulum", rows).find("f_sample"), std::string::npos);
}

}  // namespace
}  // namespace metapg
