#pragma once

// A small run in a store, and what `metapg show` and the report read of it: shared by the
// readers' test (store_readers_test.cc) and what readers cost a writer
// (bench/store_readers_bench.cc).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "metapg/core/check.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

// `graphs` graphs, each with a queued job; the first `evaluated` of them claimed and done;
// one generation (repeat 0, generation 0) of them all.
inline void FillSmallRun(const std::string& location, int graphs, int evaluated) {
  auto store = ExperimentStore::Open(location);
  store->SetMeta("config", "x = 1");
  std::vector<int64_t> population;
  for (int i = 0; i < graphs; ++i) {
    const std::string hash = "h" + std::to_string(i);
    population.push_back(store->PutGraph("{\"g\":" + std::to_string(i) + "}", hash, true, ""));
    store->EnqueueJob(hash, EvaluationPhase::kTrain, population.back());
  }
  for (int i = 0; i < evaluated; ++i) {
    const std::optional<Job> job = store->ClaimJob("w", 600);
    EvaluationRecord record;
    record.functional_hash = job->functional_hash;
    record.perf = i;
    store->CompleteJob(job->id, "w", record);
  }
  store->SaveGeneration(0, 0, population, "{}");
}

// Reads the last generation of repeat 0 and its members' evaluations, the config and the
// counts; returns how many members have an evaluation.
inline size_t ReadFront(ExperimentStore& store) {
  const std::optional<int> last = store.LastGeneration(0);
  METAPG_CHECK(last.has_value()) << "no generation";
  const std::optional<ExperimentStore::Generation> generation = store.LoadGeneration(0, *last);
  METAPG_CHECK(generation.has_value()) << "generation " << *last << " vanished";
  size_t evaluated = 0;
  for (const int64_t id : generation->population) {
    if (store.FindEvaluation(store.GraphHash(id), EvaluationPhase::kTrain)) ++evaluated;
  }
  store.GetMeta("config");
  store.CountJobs();
  store.CountEvaluations(EvaluationPhase::kTrain);
  store.RunningJobProgress();
  return evaluated;
}

}  // namespace metapg
