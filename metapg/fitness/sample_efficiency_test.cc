#include "metapg/fitness/sample_efficiency.h"

#include <gtest/gtest.h>

#include "metapg/fitness/fitness.h"

namespace metapg {
namespace {

std::vector<EpisodeRecord> Curve(const std::vector<double>& returns) {
  std::vector<EpisodeRecord> records;
  for (size_t i = 0; i < returns.size(); ++i) {
    EpisodeRecord r;
    r.episode = static_cast<int>(i);
    r.episode_return = returns[i];
    records.push_back(r);
  }
  return records;
}

const ReturnBounds kPendulum{-2000.0, 0.0};

TEST(SampleEfficiencyTest, IsTheMeanNormalizedReturnOverThePlannedEpisodes) {
  // normalized 0, 0.5, 0.75, 1
  EXPECT_DOUBLE_EQ(SampleEfficiency(Curve({-2000, -1000, -500, 0.5}), 4, kPendulum),
                   (0.0 + 0.5 + 0.75 + 1.0) / 4);
  // clipped like f_perf
  EXPECT_DOUBLE_EQ(SampleEfficiency(Curve({-9000, 300}), 2, kPendulum), 0.5);
}

TEST(SampleEfficiencyTest, AnEarlyRiseScoresAboveALateOneWithTheSameFinalReturn) {
  const double early = SampleEfficiency(Curve({-1500, -200, -200, -200}), 4, kPendulum);
  const double late = SampleEfficiency(Curve({-1500, -1500, -1500, -200}), 4, kPendulum);
  EXPECT_GT(early, late);
}

TEST(SampleEfficiencyTest, MissingRecordsAndLeadingEmptyIterationsCountAsZero) {
  // a seed that wrote 2 of 4 records
  EXPECT_DOUBLE_EQ(SampleEfficiency(Curve({-1000, -1000}), 4, kPendulum), 0.25);
  // rollout iterations before the first finished episode carry 0: the bottom, not the top
  EXPECT_DOUBLE_EQ(SampleEfficiency(Curve({0.0, 0.0, -1000, -1000}), 4, kPendulum), 0.25);
  // records past the plan are ignored; no plan scores 0
  EXPECT_DOUBLE_EQ(SampleEfficiency(Curve({-1000, -1000, 0.0}), 2, kPendulum), 0.5);
  EXPECT_DOUBLE_EQ(SampleEfficiency(Curve({-1000}), 0, kPendulum), 0.0);
  // NaN normalizes to 0, as in f_perf
  EXPECT_DOUBLE_EQ(SampleEfficiency(Curve({-1000, NAN}), 2, kPendulum), 0.25);
}

TEST(SampleEfficiencyTest, StabilityAdjustedOverSeedsLikeTheOtherTwo) {
  SeedScore a, b;
  a.sample = 0.6;
  b.sample = 0.2;
  const StabilityAdjusted f = AdjustForStability({a, b}, 1.0);
  EXPECT_NEAR(f.sample_mean, 0.4, 1e-12);
  EXPECT_NEAR(f.sample_std, 0.2, 1e-12);
  EXPECT_NEAR(f.sample, 0.2, 1e-12);
  EXPECT_NEAR(AdjustForStability({a, b}, 0.5).sample, 0.3, 1e-12);
}

TEST(SampleEfficiencyTest, ReadsTheStoredValueAndNothingFromOlderRecords) {
  const std::optional<StoredSample> s = StoredSampleOf(
      R"({"fitness":{"perf":0.5,"sample":0.25,"sample_mean":0.3,"sample_std":0.05}})");
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->sample, 0.25);
  EXPECT_DOUBLE_EQ(s->mean, 0.3);
  EXPECT_DOUBLE_EQ(s->std, 0.05);
  EXPECT_FALSE(StoredSampleOf(R"({"fitness":{"perf":0.5,"gen":0.4}})"));
  EXPECT_FALSE(StoredSampleOf(""));
  EXPECT_FALSE(StoredSampleOf("not json"));
}

}  // namespace
}  // namespace metapg
