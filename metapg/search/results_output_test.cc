#include "metapg/search/results_output.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "metapg/graph/graph_file.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

// 33 validated algorithms (the quick preset's count), ranked; three on the front, the warm
// start ranked 20th.
std::vector<ParetoEntry> Entries() {
  std::vector<ParetoEntry> entries(33);
  for (size_t i = 0; i < entries.size(); ++i) {
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016zx", i + 1);
    entries[i].functional_hash = hash;
    entries[i].validation.perf = 1.0 - 0.01 * static_cast<double>(i);
  }
  for (size_t i : {0, 3, 11}) entries[i].on_front = true;
  entries[19].warm_start = true;
  return entries;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(ParetoTableTest, ShowsTheFrontTheWarmStartAndTheNextFewThenSaysHowToSeeAll) {
  const std::vector<std::string> lines =
      Lines(FormatParetoTable(Entries(), {.all = false, .next_rows = 5, .dir = "runs/q"}));
  // header, front (ranks 1, 4, 12), warm start (20), the next five by rank (2, 3, 5, 6, 7)
  ASSERT_EQ(lines.size(), 1u + 3 + 1 + 5 + 1);
  std::vector<int> ranks;
  for (size_t i = 1; i + 1 < lines.size(); ++i) ranks.push_back(std::stoi(lines[i]));
  EXPECT_EQ(ranks, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 12, 20}));
  EXPECT_NE(lines[9].find("<- warm start"), std::string::npos) << lines[9];
  EXPECT_EQ(lines.back(),
            "... and 24 more of the 33 meta-validated algorithms: `metapg show runs/q --all` "
            "lists every one, as does runs/q/pareto.csv");
}

TEST(ParetoTableTest, AllListsEveryRowAndNoHint) {
  const std::vector<std::string> lines =
      Lines(FormatParetoTable(Entries(), {.all = true, .dir = "runs/q"}));
  EXPECT_EQ(lines.size(), 1u + 33);
  EXPECT_EQ(lines.back().find("more of the"), std::string::npos);
}

TEST(ParetoTableTest, ASmallTableIsWhole) {
  std::vector<ParetoEntry> entries = Entries();
  entries.resize(6);
  EXPECT_EQ(Lines(FormatParetoTable(entries)).size(), 1u + 6);
}

EvaluationRecord Failed(const std::string& reason) {
  EvaluationRecord r;
  r.status = EvaluationStatus::kFailed;
  r.reason = reason;
  r.seeds = 2;
  return r;  // perf and the rest are 0: placeholders, never to be printed
}

// Ranks 6 (shown) and 9 (hidden: after the front, the warm start and the next five) failed
// meta-validation; rank 2's meta-training failed, which is not a result.
std::vector<ParetoEntry> EntriesWithFailures() {
  std::vector<ParetoEntry> entries = Entries();
  entries[5].validation = Failed("out of memory (limit 1 MB, resident 40 MB)");
  entries[8].validation = Failed("time limit");
  entries[1].train = Failed("worker crashed");
  entries[0].validation.perf_mean = 0.5;
  return entries;
}

TEST(ParetoTableTest, AFailedEvaluationReadsFailedWithANoteNeverAScore) {
  const std::string table =
      FormatParetoTable(EntriesWithFailures(), {.all = false, .next_rows = 5, .dir = "runs/q"});
  const std::vector<std::string> lines = Lines(table);
  // rank 6: both validation cells failed, its training scores shown
  ASSERT_EQ(std::stoi(lines[6]), 6) << table;
  EXPECT_EQ(lines[6],
            "6           0000000000000006 failed                 failed                 0.000 "
            "(0.000±0.000)   0.000 (0.000±0.000)  ");
  // rank 2: validated, its training failed
  ASSERT_EQ(std::stoi(lines[2]), 2) << table;
  EXPECT_EQ(lines[2],
            "2           0000000000000002 0.990 (0.000±0.000)   0.000 (0.000±0.000)   failed       "
            "          failed                ");
  EXPECT_NE(lines[1].find("1.000 (0.500±0.000)"), std::string::npos) << lines[1];
  EXPECT_EQ(lines[lines.size() - 4].rfind("... and 24 more", 0), 0u) << table;
  EXPECT_EQ(lines[lines.size() - 3], "");
  EXPECT_EQ(lines[lines.size() - 2],
            // the hidden rank 9 counts too: --all shows it, pareto.csv holds it
            "Failed: 2 of 33 evaluations failed; the first, rank 6 (0000000000000006): out of "
            "memory (limit 1 MB, resident 40 MB). A failed cell has no score (every attempt of "
            "its evaluation failed).");
  EXPECT_EQ(lines.back(),
            "Meta-training: 1 of 33 evaluations failed; the first, rank 2 (0000000000000002): "
            "worker crashed.");
}

TEST(ParetoTableTest, OnlyFailedMetaValidationsCount) {
  const FailureTally failures = ParetoTableFailures(EntriesWithFailures());
  EXPECT_EQ(failures.failed(), 2);
  EXPECT_EQ(failures.evaluations(), 33);
  std::vector<ParetoEntry> trained_only = Entries();
  trained_only[1].train = Failed("worker crashed");
  trained_only[2].train.status = EvaluationStatus::kDiverged;  // a result, the minimum score
  trained_only[3].validation.status = EvaluationStatus::kDiverged;
  EXPECT_EQ(ParetoTableFailures(trained_only).failed(), 0);
  EXPECT_EQ(FormatParetoTable(trained_only).find("Failed:"), std::string::npos);
}

TEST(ParetoFilesTest, AFailedValidationHasEmptyNumbersInCsvAndNullScoresInJson) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "metapg_results_output_failed";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto store = ExperimentStore::Open((dir / "experiment.db").string());
  std::vector<ParetoEntry> entries(2);
  entries[0].graph_id = store->PutGraph(GraphToJson(SacGraph()), "sac", true, "");
  entries[0].functional_hash = "sac";
  entries[0].warm_start = entries[0].on_front = true;
  entries[0].validation.perf = 0.25;
  entries[1] = entries[0];
  entries[1].functional_hash = "other";
  entries[1].warm_start = entries[1].on_front = false;
  entries[1].validation = Failed("out of memory");
  entries[1].train = Failed("out of memory");
  WriteResults(dir.string(), entries, *store);

  std::ifstream csv(dir / "pareto.csv");
  std::vector<std::string> rows;
  for (std::string line; std::getline(csv, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u);
  // the columns before valid_status stay where earlier readers find them
  EXPECT_EQ(rows[0],
            "rank,functional_hash,warm_start,pareto,valid_perf,valid_gen,valid_perf_mean,"
            "valid_perf_std,valid_gen_mean,valid_gen_std,train_perf,train_gen,train_perf_mean,"
            "train_perf_std,train_gen_mean,train_gen_std,train_status,graph_file,valid_status");
  EXPECT_EQ(rows[1],
            "1,sac,1,1,0.250000,0.000000,0.000000,0.000000,0.000000,0.000000,0.000000,0.000000,"
            "0.000000,0.000000,0.000000,0.000000,ok,graphs/warm_start_sac.json,ok");
  EXPECT_EQ(rows[2], "2,other,0,0,,,,,,,,,,,,,failed,,failed");

  std::ifstream json_file(dir / "pareto.json");
  const nlohmann::json list = nlohmann::json::parse(json_file);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]["validation"]["perf"], 0.25);
  for (const char* phase : {"validation", "training"}) {
    const nlohmann::json& scores = list[1][phase];
    EXPECT_EQ(scores["status"], "failed") << phase;
    EXPECT_EQ(scores["reason"], "out of memory") << phase;
    for (const char* key : {"perf", "gen", "perf_mean", "perf_std", "gen_mean", "gen_std"}) {
      EXPECT_TRUE(scores[key].is_null()) << phase << " " << key << ": " << scores[key];
    }
  }
  fs::remove_all(dir);
}

TEST(RunSummaryTest, IsOneLineOfTheWholeExperiment) {
  RunSummary s;
  s.generations = 3;
  s.children = 12;
  s.cache_hits = 5;
  s.invalid = 1;
  s.trained = {.ok = 5, .diverged = 1, .early_stopped = 0, .failed = 1};
  s.validated = 4;
  EXPECT_EQ(FormatRunSummary(s),
            "summary: 3 generation(s) saved; children 12 (cache hits 5, invalid 1); "
            "meta-trained 7 (diverged 1, early-stopped 0, failed 1); meta-validated 4\n");
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

// A three-objective run's files and table: f_sample after the columns earlier readers know.
TEST(ParetoFilesTest, AThreeObjectiveRunAddsFSampleLast) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "metapg_results_output_sample";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto store = ExperimentStore::Open((dir / "experiment.db").string());
  std::vector<ParetoEntry> entries(2);
  entries[0].graph_id = store->PutGraph(GraphToJson(SacGraph()), "sac", true, "");
  entries[0].functional_hash = "sac";
  entries[0].warm_start = entries[0].on_front = true;
  entries[0].validation.result_json =
      R"({"fitness":{"sample":0.5,"sample_mean":0.625,"sample_std":0.125}})";
  entries[0].train.result_json = R"({"fitness":{"sample":0.25}})";
  entries[1] = entries[0];
  entries[1].functional_hash = "other";
  entries[1].warm_start = entries[1].on_front = false;
  entries[1].validation = Failed("out of memory");
  WriteResults(dir.string(), entries, *store, /*sample=*/true);

  std::ifstream csv(dir / "pareto.csv");
  std::vector<std::string> rows;
  for (std::string line; std::getline(csv, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_NE(rows[0].find(",valid_status,valid_sample,valid_sample_mean,valid_sample_std,"
                         "train_sample,train_sample_mean,train_sample_std"),
            std::string::npos)
      << rows[0];
  EXPECT_NE(rows[1].find(",ok,0.500000,0.625000,0.125000,0.250000,0.250000,0.000000"),
            std::string::npos)
      << rows[1];
  EXPECT_NE(rows[2].find(",failed,,,,0.250000,"), std::string::npos) << rows[2];
  std::ifstream json_file(dir / "pareto.json");
  const nlohmann::json list = nlohmann::json::parse(json_file);
  EXPECT_EQ(list[0]["validation"]["sample"], 0.5);
  EXPECT_EQ(list[0]["validation"]["sample_std"], 0.125);
  EXPECT_TRUE(list[1]["validation"]["sample"].is_null());

  const std::string table = FormatParetoTable(entries, {.all = true, .sample = true});
  EXPECT_NE(table.find("valid sample (mean±std)"), std::string::npos) << table;
  EXPECT_NE(table.find("0.500 (0.625±0.125)"), std::string::npos) << table;
  EXPECT_EQ(FormatParetoTable(entries, {.all = true}).find("sample"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace metapg
