#include "metapg/search/failed_evaluations.h"

namespace metapg {

bool IsFailed(const std::optional<EvaluationRecord>& record) {
  return record && record->status == EvaluationStatus::kFailed;
}

void FailureTally::Add(const std::string& what, const std::optional<EvaluationRecord>& record) {
  if (!record) return;
  ++evaluations_;
  if (!IsFailed(record)) return;
  if (failed_++ == 0) {
    first_ = what + ": " + (record->reason.empty() ? "no reason recorded" : record->reason);
  }
}

void FailureTally::Merge(const std::string& prefix, const FailureTally& other) {
  if (failed_ == 0 && other.failed_ > 0) first_ = prefix + other.first_;
  failed_ += other.failed_;
  evaluations_ += other.evaluations_;
}

std::string FailureTally::Summary() const {
  if (failed_ == 0) return "";
  return std::to_string(failed_) + " of " + std::to_string(evaluations_) + " evaluation" +
         (evaluations_ == 1 ? "" : "s") + " failed; the first, " + first_;
}

std::string FailureTally::Note() const {
  if (failed_ == 0) return "";
  return "\nFailed: " + Summary() +
         ". A failed cell has no score (every attempt of its evaluation failed).\n";
}

void ThrowIfFailed(const FailureTally& tally, const std::string& table) {
  if (tally.failed() == 0) return;
  throw FailedEvaluationsError(table + ": " + tally.Summary());
}

}  // namespace metapg
