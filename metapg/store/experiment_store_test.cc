#include "metapg/store/experiment_store.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "metapg/core/error.h"
#include "metapg/store/damaged_store.h"
#include "metapg/store/store_backends_for_test.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {
namespace {

std::vector<double> Fractions(const std::vector<JobProgress>& running) {
  std::vector<double> out;
  for (const JobProgress& j : running) out.push_back(j.fraction);
  return out;
}

// A store on a clock the test moves by hand, on each backend of the binary.
class ExperimentStoreTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    location_ = NewStoreLocation(GetParam(), dir_);
    store_ = ExperimentStore::Open(location_, [this] { return now_; });
  }
  int64_t Graph(int i) {
    return store_->PutGraph("{\"g\":" + std::to_string(i) + "}", Hash(i), true, "");
  }
  static std::string Hash(int i) { return "hash" + std::to_string(i); }
  static EvaluationRecord Result(const std::string& hash, double perf) {
    EvaluationRecord record;
    record.functional_hash = hash;
    record.perf = perf;
    record.gen = perf / 2;
    record.seeds = 3;
    record.result_json = "{\"perf\":" + std::to_string(perf) + "}";
    return record;
  }

  TempDirForTest dir_;
  std::string location_;
  double now_ = 1000;
  std::unique_ptr<ExperimentStore> store_;
};

TEST_P(ExperimentStoreTest, MetaRoundTripsAndOverwrites) {
  EXPECT_EQ(store_->GetMeta("config"), std::nullopt);
  store_->SetMeta("config", "a = 1");
  store_->SetMeta("config", "a = 2");
  store_->SetMeta("config_hash", "abc");
  EXPECT_EQ(store_->GetMeta("config"), "a = 2");
  EXPECT_EQ(store_->GetMeta("config_hash"), "abc");
  EXPECT_EQ(store_->GetMeta("schema_version"), std::to_string(ExperimentStore::kSchemaVersion));
}

TEST_P(ExperimentStoreTest, GraphsAreDeduplicatedByText) {
  const int64_t a = store_->PutGraph("{\"a\":1}", "ha", true, "");
  const int64_t b = store_->PutGraph("{\"b\":1}", "hb", false, "cycle");
  EXPECT_NE(a, b);
  EXPECT_EQ(store_->PutGraph("{\"a\":1}", "ha", true, ""), a);
  EXPECT_EQ(store_->GraphJson(b), "{\"b\":1}");
  EXPECT_EQ(store_->GraphHash(b), "hb");
  EXPECT_THROW(store_->PutGraph("{\"a\":1}", "other", true, ""), InternalError);
  EXPECT_THROW(store_->GraphJson(b + 100), DamagedStoreError);  // ids come from its rows
}

TEST_P(ExperimentStoreTest, EvaluationRoundTripsAndIsOrderedById) {
  for (int i : {3, 1, 2}) store_->EnqueueJob(Hash(i), EvaluationPhase::kTrain, Graph(i));
  EvaluationRecord full = Result(Hash(3), 0.5);
  full.status = EvaluationStatus::kEarlyStopped;
  full.reason = "below threshold";
  full.perf_mean = 0.6;
  full.perf_std = 0.1;
  full.gen_mean = std::numeric_limits<double>::quiet_NaN();  // stored as NULL
  full.gen_std = std::numeric_limits<double>::infinity();
  full.seconds = 12.5;
  full.host = "node7";
  full.isa = "avx512_core";
  for (int expected : {3, 1, 2}) {
    std::optional<Job> job = store_->ClaimJob("w", 60);
    ASSERT_TRUE(job.has_value());
    ASSERT_EQ(job->functional_hash, Hash(expected));
    ASSERT_TRUE(
        store_->CompleteJob(job->id, "w", expected == 3 ? full : Result(Hash(expected), expected)));
  }
  std::optional<EvaluationRecord> found = store_->FindEvaluation(Hash(3), EvaluationPhase::kTrain);
  ASSERT_TRUE(found.has_value());
  EXPECT_GT(found->id, 0);
  EXPECT_EQ(found->status, EvaluationStatus::kEarlyStopped);
  EXPECT_EQ(found->reason, "below threshold");
  EXPECT_EQ(found->perf, 0.5);
  EXPECT_EQ(found->gen, 0.25);
  EXPECT_EQ(found->perf_mean, 0.6);
  EXPECT_EQ(found->perf_std, 0.1);
  EXPECT_TRUE(std::isnan(found->gen_mean));
  EXPECT_EQ(found->gen_std, std::numeric_limits<double>::infinity());
  EXPECT_EQ(found->seeds, 3);
  EXPECT_EQ(found->seconds, 12.5);
  EXPECT_EQ(found->result_json, full.result_json);
  EXPECT_EQ(found->host, "node7");
  EXPECT_EQ(found->isa, "avx512_core");
  EXPECT_EQ(store_->FindEvaluation(Hash(3), EvaluationPhase::kValidate), std::nullopt);

  std::vector<EvaluationRecord> all = store_->AllEvaluations(EvaluationPhase::kTrain);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].functional_hash, Hash(3));
  EXPECT_EQ(all[1].functional_hash, Hash(1));
  EXPECT_EQ(all[2].functional_hash, Hash(2));
  EXPECT_LT(all[0].id, all[1].id);
  EXPECT_LT(all[1].id, all[2].id);
  EXPECT_TRUE(store_->AllEvaluations(EvaluationPhase::kValidate).empty());
}

TEST_P(ExperimentStoreTest, EnqueueIsIdempotentPerHashAndPhase) {
  const int64_t g = Graph(1);
  EXPECT_TRUE(store_->EnqueueJob(Hash(1), EvaluationPhase::kTrain, g));
  EXPECT_FALSE(store_->EnqueueJob(Hash(1), EvaluationPhase::kTrain, g));
  EXPECT_TRUE(store_->EnqueueJob(Hash(1), EvaluationPhase::kValidate, g));
  EXPECT_EQ(store_->CountJobs().queued, 2);
  std::optional<Job> job = store_->ClaimJob("w", 60);
  ASSERT_TRUE(store_->CompleteJob(job->id, "w", Result(Hash(1), 1)));
  EXPECT_FALSE(store_->EnqueueJob(Hash(1), EvaluationPhase::kTrain, g));  // done stays done
  EXPECT_THROW(store_->EnqueueJob(Hash(2), EvaluationPhase::kTrain, g + 100), InternalError)
      << "a job of an unknown graph";
}

TEST_P(ExperimentStoreTest, ClaimTakesOldestAndSetsLease) {
  for (int i = 0; i < 3; ++i) store_->EnqueueJob(Hash(i), EvaluationPhase::kTrain, Graph(i));
  std::optional<Job> first = store_->ClaimJob("w1", 30);
  std::optional<Job> second = store_->ClaimJob("w2", 30);
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->functional_hash, Hash(0));
  EXPECT_EQ(second->functional_hash, Hash(1));
  EXPECT_LT(first->id, second->id);
  EXPECT_EQ(first->lease_owner, "w1");
  EXPECT_EQ(first->lease_expiry, 1030);
  EXPECT_EQ(first->attempts, 0);
  EXPECT_EQ(first->graph_id, store_->PutGraph("{\"g\":0}", Hash(0), true, ""));
  ASSERT_EQ(store_->JobsLeasedBy("w1").size(), 1u);
  EXPECT_EQ(store_->JobsLeasedBy("w1")[0].id, first->id);
  EXPECT_TRUE(store_->JobsLeasedBy("nobody").empty());
  JobCounts counts = store_->CountJobs();
  EXPECT_EQ(counts.queued, 1);
  EXPECT_EQ(counts.running, 2);
  ASSERT_TRUE(store_->ClaimJob("w3", 30).has_value());
  EXPECT_EQ(store_->ClaimJob("w4", 30), std::nullopt);
}

TEST_P(ExperimentStoreTest, HeartbeatsRecordProgressAndAClaimStartsItAtZero) {
  store_->EnqueueJob(Hash(1), EvaluationPhase::kTrain, Graph(1));
  store_->EnqueueJob(Hash(2), EvaluationPhase::kTrain, Graph(2));
  std::optional<Job> a = store_->ClaimJob("w1", 10);
  std::optional<Job> b = store_->ClaimJob("w2", 10);
  EXPECT_EQ(Fractions(store_->RunningJobProgress()), (std::vector<double>{0.0, 0.0}));
  EXPECT_TRUE(store_->RenewLease(a->id, "w1", 10, 0.25));
  EXPECT_TRUE(store_->RenewLease(b->id, "w2", 10, 1.5));  // clamped
  EXPECT_EQ(Fractions(store_->RunningJobProgress()), (std::vector<double>{0.25, 1.0}));
  EXPECT_TRUE(store_->RenewLease(a->id, "w1", 10));        // no progress given: unchanged
  EXPECT_FALSE(store_->RenewLease(a->id, "w2", 10, 0.9));  // not the owner: unchanged
  EXPECT_EQ(Fractions(store_->RunningJobProgress()), (std::vector<double>{0.25, 1.0}));
  // a job that goes back to the queue and is claimed again starts from zero.
  store_->FailJob(a->id, "w1", "worker died", 3);
  EXPECT_EQ(Fractions(store_->RunningJobProgress()), (std::vector<double>{1.0}));
  ASSERT_TRUE(store_->ClaimJob("w3", 10).has_value());
  EXPECT_EQ(Fractions(store_->RunningJobProgress()), (std::vector<double>{0.0, 1.0}));
}

TEST_P(ExperimentStoreTest, CompleteNeedsTheCurrentLease) {
  store_->EnqueueJob(Hash(1), EvaluationPhase::kTrain, Graph(1));
  std::optional<Job> job = store_->ClaimJob("w1", 10);
  EXPECT_FALSE(store_->CompleteJob(job->id, "w2", Result(Hash(1), 1))) << "not the owner";
  EXPECT_THROW(store_->CompleteJob(job->id, "w1", Result(Hash(2), 1)), InternalError)
      << "a result for another hash";
  EXPECT_EQ(store_->CountJobs().running, 1) << "the failed complete rolled back";

  now_ += 8;
  EXPECT_TRUE(store_->RenewLease(job->id, "w1", 10));  // now expires at 1018
  EXPECT_FALSE(store_->RenewLease(job->id, "w2", 10));
  now_ += 9;
  EXPECT_EQ(store_->ExpireLeases(3), 0);
  now_ += 2;  // 1019: past the lease
  EXPECT_FALSE(store_->RenewLease(job->id, "w1", 10));
  EXPECT_FALSE(store_->CompleteJob(job->id, "w1", Result(Hash(1), 1)));
  EXPECT_EQ(store_->FindEvaluation(Hash(1), EvaluationPhase::kTrain), std::nullopt);
  EXPECT_EQ(store_->CountJobs().running, 1);

  EXPECT_EQ(store_->ExpireLeases(3), 1);
  std::optional<Job> retry = store_->ClaimJob("w2", 10);
  ASSERT_TRUE(retry.has_value());
  EXPECT_EQ(retry->id, job->id);
  EXPECT_EQ(retry->attempts, 1);
  EXPECT_FALSE(store_->CompleteJob(job->id, "w1", Result(Hash(1), 1))) << "taken away";
  EXPECT_TRUE(store_->CompleteJob(job->id, "w2", Result(Hash(1), 2)));
  EXPECT_FALSE(store_->CompleteJob(job->id, "w2", Result(Hash(1), 3))) << "no double commit";
  std::vector<EvaluationRecord> all = store_->AllEvaluations(EvaluationPhase::kTrain);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].perf, 2);
  EXPECT_EQ(store_->CountJobs().done, 1);
}

TEST_P(ExperimentStoreTest, ExpiredLeasesRequeueThenFail) {
  store_->EnqueueJob(Hash(1), EvaluationPhase::kValidate, Graph(1));
  for (int attempt = 1; attempt <= 3; ++attempt) {
    std::optional<Job> job = store_->ClaimJob("w" + std::to_string(attempt), 5);
    ASSERT_TRUE(job.has_value()) << attempt;
    EXPECT_EQ(job->attempts, attempt - 1);
    now_ += 6;
    EXPECT_EQ(store_->ExpireLeases(/*max_attempts=*/3), 1);
    if (attempt < 3) {
      EXPECT_EQ(store_->CountJobs().queued, 1);
      EXPECT_EQ(store_->FindEvaluation(Hash(1), EvaluationPhase::kValidate), std::nullopt);
    }
  }
  JobCounts counts = store_->CountJobs();
  EXPECT_EQ(counts.failed, 1);
  EXPECT_EQ(counts.queued + counts.running + counts.done, 0);
  std::optional<EvaluationRecord> failed =
      store_->FindEvaluation(Hash(1), EvaluationPhase::kValidate);
  ASSERT_TRUE(failed.has_value());
  EXPECT_EQ(failed->status, EvaluationStatus::kFailed);
  EXPECT_EQ(failed->reason, "lease expired (worker w3)");
  EXPECT_EQ(failed->perf, 0);
  EXPECT_EQ(failed->gen, 0);
  EXPECT_EQ(store_->ClaimJob("w", 5), std::nullopt);
  EXPECT_EQ(store_->ExpireLeases(3), 0);
}

TEST_P(ExperimentStoreTest, FailJobRequeuesThenRecordsFailure) {
  store_->EnqueueJob(Hash(1), EvaluationPhase::kTrain, Graph(1));
  std::optional<Job> job = store_->ClaimJob("w1", 60);
  EXPECT_FALSE(store_->FailJob(job->id, "w2", "not mine", 2));
  EXPECT_EQ(store_->CountJobs().running, 1);
  EXPECT_TRUE(store_->FailJob(job->id, "w1", "out of memory", 2));
  EXPECT_EQ(store_->CountJobs().queued, 1);
  EXPECT_TRUE(store_->JobsLeasedBy("w1").empty());
  EXPECT_FALSE(store_->CompleteJob(job->id, "w1", Result(Hash(1), 1)));
  job = store_->ClaimJob("w2", 60);
  EXPECT_EQ(job->attempts, 1);
  EXPECT_TRUE(store_->FailJob(job->id, "w2", "worker died", 2));
  EXPECT_EQ(store_->CountJobs().failed, 1);
  std::optional<EvaluationRecord> failed = store_->FindEvaluation(Hash(1), EvaluationPhase::kTrain);
  ASSERT_TRUE(failed.has_value());
  EXPECT_EQ(failed->status, EvaluationStatus::kFailed);
  EXPECT_EQ(failed->reason, "worker died");
  EXPECT_EQ(failed->perf, 0);
  EXPECT_EQ(failed->gen, 0);
  EXPECT_FALSE(store_->FailJob(job->id, "w2", "again", 2)) << "a failed job stays failed";
}

TEST_P(ExperimentStoreTest, RequeueRunningJobsCountsNoAttempt) {
  store_->EnqueueJob(Hash(1), EvaluationPhase::kTrain, Graph(1));
  store_->EnqueueJob(Hash(2), EvaluationPhase::kTrain, Graph(2));
  std::optional<Job> job = store_->ClaimJob("dead-coordinators-worker", 60);
  EXPECT_EQ(store_->RequeueRunningJobs(), 1);
  EXPECT_EQ(store_->CountJobs().queued, 2);
  EXPECT_FALSE(store_->CompleteJob(job->id, "dead-coordinators-worker", Result(Hash(1), 1)));
  std::optional<Job> again = store_->ClaimJob("w", 60);
  EXPECT_EQ(again->id, job->id);
  EXPECT_EQ(again->attempts, 0);
  EXPECT_EQ(store_->RequeueRunningJobs(), 1);
  EXPECT_EQ(store_->RequeueRunningJobs(), 0);
}

TEST_P(ExperimentStoreTest, ReleaseGivesTheJobBackWithoutAnAttempt) {
  store_->EnqueueJob(Hash(1), EvaluationPhase::kTrain, Graph(1));
  std::optional<Job> job = store_->ClaimJob("w1", 60);
  EXPECT_FALSE(store_->ReleaseClaim(job->id, "w2", job->claim)) << "not the owner";
  EXPECT_TRUE(store_->ReleaseClaim(job->id, "w1", job->claim));
  EXPECT_FALSE(store_->ReleaseClaim(job->id, "w1", job->claim)) << "already back";
  EXPECT_EQ(store_->CountJobs().queued, 1);
  EXPECT_FALSE(store_->CompleteJob(job->id, "w1", Result(Hash(1), 1)));
  std::optional<Job> again = store_->ClaimJob("w2", 60);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->id, job->id);
  EXPECT_EQ(again->attempts, 0);
}

TEST_P(ExperimentStoreTest, GenerationsRoundTripAndNeverOverwrite) {
  EXPECT_EQ(store_->LastGeneration(0), std::nullopt);
  const std::vector<int64_t> population = {Graph(2), Graph(0), Graph(1), Graph(0)};
  store_->SaveGeneration(0, 0, population, "{\"rng\":1}");
  store_->SaveGeneration(0, 1, {Graph(3)}, "{}");
  store_->SaveGeneration(1, 0, {}, "{\"empty\":true}");
  std::optional<ExperimentStore::Generation> g = store_->LoadGeneration(0, 0);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->repeat, 0);
  EXPECT_EQ(g->generation, 0);
  EXPECT_EQ(g->population, population);
  EXPECT_EQ(g->extra_json, "{\"rng\":1}");
  EXPECT_EQ(store_->LoadGeneration(1, 0)->population.size(), 0u);
  EXPECT_EQ(store_->LoadGeneration(0, 2), std::nullopt);
  EXPECT_EQ(store_->LastGeneration(0), 1);
  EXPECT_EQ(store_->LastGeneration(1), 0);
  EXPECT_EQ(store_->LastGeneration(2), std::nullopt);
  EXPECT_THROW(store_->SaveGeneration(0, 1, {Graph(1)}, "{}"), InternalError);
  EXPECT_EQ(store_->LoadGeneration(0, 1)->population, std::vector<int64_t>{Graph(3)});
  EXPECT_THROW(store_->SaveGeneration(0, 2, {Graph(1), 999}, "{}"), InternalError)
      << "an unknown graph id";
  EXPECT_EQ(store_->LastGeneration(0), 1) << "the failed save left nothing behind";
}

TEST_P(ExperimentStoreTest, ReopenedStoreKeepsEverything) {
  const int64_t g = Graph(1);
  store_->SetMeta("k", "v");
  store_->EnqueueJob(Hash(1), EvaluationPhase::kTrain, g);
  store_->SaveGeneration(0, 0, {g}, "{}");
  store_.reset();
  store_ = ExperimentStore::Open(location_);
  EXPECT_EQ(store_->GetMeta("k"), "v");
  EXPECT_EQ(store_->GraphJson(g), "{\"g\":1}");
  EXPECT_EQ(store_->CountJobs().queued, 1);
  EXPECT_EQ(store_->LastGeneration(0), 0);
}

INSTANTIATE_TEST_SUITE_P(Backends, ExperimentStoreTest, ::testing::ValuesIn(StoreBackendsForTest()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace metapg
