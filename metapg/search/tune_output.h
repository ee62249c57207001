#pragma once

// What `metapg tune` prints and writes, and reading a finished (or running) tune back from its
// directory: the table of every configuration with its scores at the highest rung it reached,
// the best performer and best generalizer with their meta-validation scores, and
// DIR/tune.json and DIR/tune.csv. A failed trial or validation shows as "failed", never as a
// score (failed_evaluations.h): the summary ends with how many failed and the first reason.

#include <nlohmann/json.hpp>
#include <string>

#include "metapg/config/experiment_config.h"
#include "metapg/search/failed_evaluations.h"
#include "metapg/search/tune.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

// Every configuration, by rank at the highest rung it reached (f_perf, then index).
std::string FormatTuneTable(const TuneResult& result);
// The two winners, their settings, training fitness and validation mean ± s.e.m., then the
// failures' note.
std::string FormatTuneSummary(const TuneResult& result);
// Every trial at every rung it was scored at; TuneFailures adds the two validations.
FailureTally TuneTrialFailures(const TuneResult& result);
FailureTally TuneFailures(const TuneResult& result);
std::string TuneTableCsv(const TuneResult& result);
nlohmann::json TuneResultToJson(const TuneResult& result, const TuneSpec& spec,
                                const ExperimentConfig& config);
void WriteTuneResults(const std::string& dir, const TuneResult& result, const TuneSpec& spec,
                      const ExperimentConfig& config);

bool IsTuneStore(ExperimentStore& store);
// The spec stored by `metapg tune`; a DamagedStoreError when it does not parse.
TuneSpec LoadStoredTuneSpec(ExperimentStore& store);

struct StoredTune {
  ExperimentConfig config;
  TuneSpec spec;
  TuneResult result;
};
// DIR/experiment.db of a tune, read only (an InputError when DIR holds no tune).
StoredTune ReadTuneDir(const std::string& dir);

}  // namespace metapg
