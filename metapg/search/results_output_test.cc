#include "metapg/search/results_output.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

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
