#include "metapg/search/objective_set.h"

#include <algorithm>
#include <optional>

#include "metapg/core/check.h"
#include "metapg/fitness/sample_efficiency.h"

namespace metapg {

bool HasSampleObjective(const ExperimentConfig& config) {
  const std::vector<std::string>& list = config.evolution.objectives;
  return std::find(list.begin(), list.end(), "sample") != list.end();
}

double SampleOf(const EvaluationRecord& record) {
  const std::optional<StoredSample> s = StoredSampleOf(record.result_json);
  return s ? s->sample : 0.0;
}

double SampleMeanOf(const EvaluationRecord& record) {
  const std::optional<StoredSample> s = StoredSampleOf(record.result_json);
  return s ? s->mean : 0.0;
}

double SampleStdOf(const EvaluationRecord& record) {
  const std::optional<StoredSample> s = StoredSampleOf(record.result_json);
  return s ? s->std : 0.0;
}

Objectives ObjectivesOf(const EvaluationRecord& record, const ExperimentConfig& config) {
  Objectives out;
  for (const std::string& name : config.evolution.objectives) {
    if (name == "perf") {
      out.push_back(record.perf);
    } else if (name == "gen") {
      out.push_back(record.gen);
    } else if (name == "sample") {
      out.push_back(SampleOf(record));
    } else {
      throw InternalError("unknown objective '" + name + "' (the config check admits none)");
    }
  }
  return out;
}

Objectives WorstObjectives(const ExperimentConfig& config) {
  return Objectives(config.evolution.objectives.size(), 0.0);
}

std::string ObjectivesText(const std::vector<std::string>& objectives) {
  std::string out;
  for (const std::string& o : objectives) out += (out.empty() ? "" : ", ") + o;
  return out;
}

std::string ObjectivesChangeReason(const ExperimentConfig& stored, const ExperimentConfig& given) {
  if (stored.evolution.objectives == given.evolution.objectives) return "";
  return "it was run with objectives " + ObjectivesText(stored.evolution.objectives) +
         ", the config gives " + ObjectivesText(given.evolution.objectives) +
         "; the stored fronts are of the former (start a new --out for the latter)";
}

}  // namespace metapg
