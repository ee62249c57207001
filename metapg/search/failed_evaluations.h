#pragma once

// Failed evaluations in the tables that tune, transfer and show --tables print. A failed
// evaluation (its worker crashed, ran out of memory or time on every attempt, MuJoCo raised
// an error) has no score: the store keeps the minimum fitness only so that the search can
// rank it. A table shows its cells as "failed", never as a number, adds one note with how
// many failed and the first one's reason, and the command then ends with a
// FailedEvaluationsError: one line on stderr and exit kFailedEvaluationsExitCode, so that a
// script never takes such a table for a result.

#include <optional>
#include <stdexcept>
#include <string>

#include "metapg/store/experiment_store.h"

namespace metapg {

inline constexpr int kFailedEvaluationsExitCode = 4;

bool IsFailed(const std::optional<EvaluationRecord>& record);

// Counts the evaluations behind a table and keeps the first failure's reason.
class FailureTally {
 public:
  // `what` names the evaluation in the note ("SAC (tuned), best performance"); a missing
  // record (not run) counts as neither.
  void Add(const std::string& what, const std::optional<EvaluationRecord>& record);
  // Another table's evaluations, `prefix` before their names.
  void Merge(const std::string& prefix, const FailureTally& other);

  int failed() const { return failed_; }
  int evaluations() const { return evaluations_; }
  // "2 of 6 evaluations failed; the first, WHAT: REASON"; empty when none failed.
  std::string Summary() const;
  // The line a Markdown or text table ends with: "\nFailed: SUMMARY. ...\n"; empty when none.
  std::string Note() const;

 private:
  int failed_ = 0, evaluations_ = 0;
  std::string first_;
};

// The error a command ends with after printing a table with failed cells (apps/metapg/main.cc
// prints "error: WHAT" and exits kFailedEvaluationsExitCode).
class FailedEvaluationsError : public std::runtime_error {
 public:
  explicit FailedEvaluationsError(const std::string& message) : std::runtime_error(message) {}
};

// Throws a FailedEvaluationsError naming `table` when the tally holds a failure.
void ThrowIfFailed(const FailureTally& tally, const std::string& table);

}  // namespace metapg
