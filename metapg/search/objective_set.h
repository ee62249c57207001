#pragma once

// The fitness objectives a run maximizes, as its experiment's `objectives` lists them:
// (f_perf, f_gen), the paper's, or (f_perf, f_gen, f_sample). f_perf and f_gen are the store's
// columns; f_sample is read from the evaluation's result JSON (fitness/sample_efficiency.h), so
// the stores' schema and every run stored before f_sample existed stay as they were.

#include <string>
#include <vector>

#include "metapg/config/experiment_config.h"
#include "metapg/moo/objectives.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

// Whether the config's objectives include f_sample.
bool HasSampleObjective(const ExperimentConfig& config);

// The stability-adjusted f_sample of an evaluation; 0 when it records none (a failed job,
// or one stored before f_sample existed): the normalized minimum, as for the other two.
double SampleOf(const EvaluationRecord& record);
// Its mean and std over seeds, 0 when it records none.
double SampleMeanOf(const EvaluationRecord& record);
double SampleStdOf(const EvaluationRecord& record);

// The record's fitness vector, one entry per objective of the config, in its order.
Objectives ObjectivesOf(const EvaluationRecord& record, const ExperimentConfig& config);

// The normalized minimum of every objective: an invalid or unevaluated graph's fitness, and
// the hypervolume reference (0 in 2-D and 3-D alike).
Objectives WorstObjectives(const ExperimentConfig& config);

// "perf, gen, sample".
std::string ObjectivesText(const std::vector<std::string>& objectives);

// Empty when a run stored with `stored`'s objectives may be resumed with `given`'s, else the
// one-line reason naming both lists.
std::string ObjectivesChangeReason(const ExperimentConfig& stored, const ExperimentConfig& given);

}  // namespace metapg
