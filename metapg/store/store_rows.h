#pragma once

// Every row of an experiment store, backend-neutral: what `metapg store copy` reads from one
// store and writes into another (store_copy.h), so a run can move between a laptop's SQLite
// file and a cluster's PostgreSQL schema and back with its rows unchanged.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "metapg/store/experiment_store.h"

namespace metapg {

struct StoreRows {
  struct Graph {
    int64_t id = 0;
    std::string json, functional_hash;
    bool valid = true;
    std::string invalid_reason;
    bool operator==(const Graph&) const = default;
  };
  struct Evaluation {
    EvaluationRecord record;  // with its id
    double created = 0;
  };
  struct Job {
    int64_t id = 0;
    std::string functional_hash;
    EvaluationPhase phase = EvaluationPhase::kTrain;
    int64_t graph_id = 0;
    std::string state;  // queued, running, done, failed
    int attempts = 0;
    std::optional<std::string> lease_owner;
    std::optional<double> lease_expiry;
    std::string last_error;
    double progress = 0;
    int64_t claims = 0;  // PostgreSQL's fencing token; SQLite keeps none (reads as 0)
    bool operator==(const Job&) const = default;
  };
  struct Generation {
    int repeat = 0, generation = 0;
    std::string extra_json;
    double created = 0;
    std::vector<int64_t> members;
    bool operator==(const Generation&) const = default;
  };
  std::vector<std::pair<std::string, std::string>> meta;  // by key, without schema_version
  std::vector<Graph> graphs;                              // each list by id / key
  std::vector<Evaluation> evaluations;
  std::vector<Job> jobs;
  std::vector<Generation> generations;
};

}  // namespace metapg
