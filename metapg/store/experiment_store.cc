#include "metapg/store/experiment_store.h"

#include <string>

#include "metapg/core/error.h"
#include "metapg/store/damaged_store.h"
#include "metapg/store/postgres_experiment_store.h"
#include "metapg/store/sqlite_experiment_store.h"

namespace metapg {

std::string_view PhaseName(EvaluationPhase phase) {
  switch (phase) {
    case EvaluationPhase::kTrain:
      return "train";
    case EvaluationPhase::kValidate:
      return "validate";
  }
  throw InternalError("unknown EvaluationPhase " + std::to_string(static_cast<int>(phase)));
}

std::string_view StatusName(EvaluationStatus status) {
  switch (status) {
    case EvaluationStatus::kOk:
      return "ok";
    case EvaluationStatus::kDiverged:
      return "diverged";
    case EvaluationStatus::kEarlyStopped:
      return "early_stopped";
    case EvaluationStatus::kFailed:
      return "failed";
  }
  throw InternalError("unknown EvaluationStatus " + std::to_string(static_cast<int>(status)));
}

EvaluationPhase PhaseFromStoredName(const std::string& name, const std::string& location) {
  if (name == "train") return EvaluationPhase::kTrain;
  if (name == "validate") return EvaluationPhase::kValidate;
  throw DamagedStoreError(location, "it holds an unknown evaluation phase '" + name + "'");
}

EvaluationStatus StatusFromStoredName(const std::string& name, const std::string& location) {
  if (name == "ok") return EvaluationStatus::kOk;
  if (name == "diverged") return EvaluationStatus::kDiverged;
  if (name == "early_stopped") return EvaluationStatus::kEarlyStopped;
  if (name == "failed") return EvaluationStatus::kFailed;
  throw DamagedStoreError(location, "it holds an unknown evaluation status '" + name + "'");
}

int& EvaluationCounts::of(EvaluationStatus status) {
  switch (status) {
    case EvaluationStatus::kOk:
      return ok;
    case EvaluationStatus::kDiverged:
      return diverged;
    case EvaluationStatus::kEarlyStopped:
      return early_stopped;
    case EvaluationStatus::kFailed:
      return failed;
  }
  throw InternalError("unknown EvaluationStatus " + std::to_string(static_cast<int>(status)));
}

bool ExperimentStore::IsPostgresLocation(std::string_view location) {
  return location.starts_with("postgresql://") || location.starts_with("postgres://");
}

std::unique_ptr<ExperimentStore> ExperimentStore::Open(const std::string& location, Clock clock) {
  if (IsPostgresLocation(location))
    return PostgresExperimentStore::Open(location, std::move(clock));
  return SqliteExperimentStore::Open(location, std::move(clock));
}

}  // namespace metapg
