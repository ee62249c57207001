#pragma once

// What an experiment leaves in its output directory (issue: evolve, item 8): pareto.json and
// pareto.csv with every meta-validated algorithm (stability-adjusted and raw scores on
// meta-training and meta-validation; the warm start marked), and for each Pareto-optimal
// algorithm and the warm start its graph file, its equations and its DOT drawing.

#include <string>
#include <vector>

#include "metapg/search/evolution.h"
#include "metapg/search/failed_evaluations.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

// `sample` (a run whose objectives include f_sample) adds its scores: "sample", "sample_mean"
// and "sample_std" in pareto.json, and six last columns valid_sample, valid_sample_mean,
// valid_sample_std, train_sample, train_sample_mean, train_sample_std in pareto.csv.
void WriteResults(const std::string& dir, const std::vector<ParetoEntry>& entries,
                  ExperimentStore& store, bool sample = false);

struct ParetoTableOptions {
  bool all = false;     // every meta-validated algorithm (`metapg show DIR --all`)
  int next_rows = 5;    // otherwise the front and the warm start, then this many more by rank
  std::string dir;      // the experiment's directory, for the line that says how to see all
  bool sample = false;  // an f_sample column (a run whose objectives include it)
};

// The table `metapg evolve` prints at the end and `metapg show` prints any time: rows in
// rank order (validation performance), the front marked; without `all`, rows beyond the
// front, the warm start and the next few are left out, and a last line says how many and
// how to see them. A failed evaluation's cells read "failed", never a number; a note under
// the table gives how many meta-validations failed and the first reason (and a line the same
// for meta-training, whose failures are low scores the search ranked, not results).
// pareto.csv leaves a failed evaluation's numbers empty (valid_status, the last column, and
// train_status say "failed"); pareto.json gives it null scores with its status and reason.
std::string FormatParetoTable(const std::vector<ParetoEntry>& entries,
                              const ParetoTableOptions& options = {});

// The failed meta-validations among `entries`, every one whether the table shows it or not:
// what `metapg evolve` and `metapg show DIR` end with exit 4 for. Failed meta-training is not
// counted: the search ranks such a candidate last, and the run's results are its validations.
FailureTally ParetoTableFailures(const std::vector<ParetoEntry>& entries);

// One line of what the whole experiment did, from the store (RunSummary): the same for a run
// that was interrupted and resumed as for one that was not.
std::string FormatRunSummary(const RunSummary& summary);

// While an experiment runs: the first front of everything meta-trained so far; `sample` ranks
// on f_sample too and shows it (a three-objective run).
std::string FormatTrainingFront(ExperimentStore& store, bool sample = false);

}  // namespace metapg
