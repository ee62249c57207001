// store copy: an experiment with every kind of row goes from SQLite into the binary's
// backend and back into a new SQLite file with every row unchanged, and the copy works as a
// store (new ids follow the copied ones).

#include "metapg/store/store_copy.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

#include "metapg/core/error.h"
#include "metapg/store/experiment_store.h"
#include "metapg/store/store_backends_for_test.h"

namespace metapg {
namespace {

bool SameDouble(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}

void ExpectSameRows(const StoreRows& a, const StoreRows& b) {
  EXPECT_EQ(a.meta, b.meta);
  EXPECT_EQ(a.graphs, b.graphs);
  EXPECT_EQ(a.jobs, b.jobs);
  EXPECT_EQ(a.generations, b.generations);
  ASSERT_EQ(a.evaluations.size(), b.evaluations.size());
  for (size_t i = 0; i < a.evaluations.size(); ++i) {
    const EvaluationRecord& x = a.evaluations[i].record;
    const EvaluationRecord& y = b.evaluations[i].record;
    EXPECT_EQ(x.id, y.id) << i;
    EXPECT_EQ(x.functional_hash, y.functional_hash) << i;
    EXPECT_EQ(x.phase, y.phase) << i;
    EXPECT_EQ(x.status, y.status) << i;
    EXPECT_EQ(x.reason, y.reason) << i;
    EXPECT_EQ(x.seeds, y.seeds) << i;
    EXPECT_EQ(x.result_json, y.result_json) << i;
    EXPECT_EQ(x.host, y.host) << i;
    EXPECT_EQ(x.isa, y.isa) << i;
    for (auto [p, q] : {std::pair{x.perf, y.perf},
                        {x.gen, y.gen},
                        {x.perf_mean, y.perf_mean},
                        {x.perf_std, y.perf_std},
                        {x.gen_mean, y.gen_mean},
                        {x.gen_std, y.gen_std},
                        {x.seconds, y.seconds},
                        {a.evaluations[i].created, b.evaluations[i].created}}) {
      EXPECT_TRUE(SameDouble(p, q)) << i << ": " << p << " vs " << q;
    }
  }
}

// A store as a run leaves it: graphs (one invalid), done, failed, running and queued jobs,
// evaluations with NaN and infinity and a 1/3 that needs all 17 digits, two generations.
void Fill(ExperimentStore& store, double& now) {
  store.SetMeta("config", "[experiment]\nenv = \"pendulum_v1\"\n");
  store.SetMeta("config_hash", "abc");
  std::vector<int64_t> ids;
  for (int i = 0; i < 6; ++i) {
    ids.push_back(store.PutGraph("{\"g\":" + std::to_string(i) + "}", "h" + std::to_string(i),
                                 i != 4, i == 4 ? "a cycle" : ""));
    store.EnqueueJob("h" + std::to_string(i), EvaluationPhase::kTrain, ids.back());
  }
  for (int i = 0; i < 3; ++i) {
    std::optional<Job> job = store.ClaimJob("w", 10);
    EvaluationRecord r;
    r.functional_hash = job->functional_hash;
    r.perf = 1.0 / 3 + i;
    r.gen = i == 1 ? std::numeric_limits<double>::quiet_NaN() : 0.25;
    r.perf_std = std::numeric_limits<double>::infinity();
    r.seeds = 3;
    r.seconds = 12.5;
    // f_sample lives in the result JSON (fitness/sample_efficiency.h): the copy carries it
    r.result_json = "{\"seeds\":[" + std::to_string(i) +
                    "],\"fitness\":{\"sample\":0.12345678901234568,\"sample_std\":0.5}}";
    r.host = "node" + std::to_string(i);
    r.isa = "avx2";
    now += 1.5;
    ASSERT_TRUE(store.CompleteJob(job->id, "w", r));
  }
  std::optional<Job> failing = store.ClaimJob("w", 10);
  ASSERT_TRUE(store.FailJob(failing->id, "w", "out of memory", 1));
  ASSERT_TRUE(store.ClaimJob("w2", 10).has_value());  // left running
  store.SaveGeneration(0, 0, {ids[0], ids[1], ids[1], ids[2]}, "{\"rng\":\"x\"}");
  now += 2;
  store.SaveGeneration(0, 1, {ids[2], ids[0]}, "{}");
}

class StoreCopyTest : public ::testing::TestWithParam<std::string> {};

TEST_P(StoreCopyTest, ARoundTripThroughTheBackendKeepsEveryRow) {
  TempDirForTest dir;
  double now = 1000;
  const std::string source = dir.File("source.db");
  {
    std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(source, [&] { return now; });
    Fill(*store, now);
  }
  const StoreRows original = ExperimentStore::Open(source)->ReadAllRows();
  ASSERT_EQ(original.graphs.size(), 6u);
  ASSERT_EQ(original.evaluations.size(), 4u);  // 3 done, 1 failed
  const std::string middle = NewStoreLocation(GetParam(), dir);
  ExpectSameRows(CopyStore(source, middle), original);
  ExpectSameRows(ExperimentStore::Open(middle)->ReadAllRows(), original);
  const std::string back = dir.File("back.db");
  CopyStore(middle, back);
  ExpectSameRows(ExperimentStore::Open(back)->ReadAllRows(), original);

  // the copy is a working store: new rows get new ids after the copied ones
  std::unique_ptr<ExperimentStore> copy = ExperimentStore::Open(middle);
  EXPECT_EQ(copy->PutGraph("{\"g\":0}", "h0", true, ""), original.graphs[0].id);
  EXPECT_GT(copy->PutGraph("{\"new\":1}", "hnew", true, ""), original.graphs.back().id);
  std::optional<Job> queued = copy->ClaimJob("w3", 10);
  ASSERT_TRUE(queued.has_value());
  EXPECT_EQ(queued->functional_hash, "h5");
}

TEST_P(StoreCopyTest, ANonEmptyDestinationIsRefusedAndLeftAsItWas) {
  TempDirForTest dir;
  double now = 1000;
  const std::string source = dir.File("source.db");
  Fill(*ExperimentStore::Open(source, [&] { return now; }), now);
  const std::string busy = NewStoreLocation(GetParam(), dir);
  std::unique_ptr<ExperimentStore> other = ExperimentStore::Open(busy);
  other->SetMeta("config", "other");
  other->PutGraph("{\"other\":1}", "ho", true, "");
  EXPECT_THROW(CopyStore(source, busy), InputError);
  const StoreRows after = other->ReadAllRows();
  ASSERT_EQ(after.graphs.size(), 1u);
  EXPECT_EQ(after.meta, (std::vector<std::pair<std::string, std::string>>{{"config", "other"}}));
  EXPECT_THROW(CopyStore(dir.File("nothing.db"), NewStoreLocation(GetParam(), dir)), InputError)
      << "a store without an experiment";
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreCopyTest, ::testing::ValuesIn(StoreBackendsForTest()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace metapg
