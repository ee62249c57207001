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
            "algorithm,f_perf_mean,f_perf_sem,f_gen_mean,f_gen_sem\n"
            "\"Pareto 1: Best performer\",0.887000,0.000000,0.360000,0.000000\n"
            "\"SAC HPT Perf\",,,,\n");

  const std::vector<TransferRow> transfer = {
      {"Pendulum Perf.", Record(0.8, 0, 0.4, 0, 1), Record(0.7, 0, 0.5, 0, 1), "a=1", "a=2"},
      {"SAC (tuned)", std::nullopt, std::nullopt, "", ""}};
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
}

}  // namespace
}  // namespace metapg
