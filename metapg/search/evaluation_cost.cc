#include "metapg/search/evaluation_cost.h"

#include <nlohmann/json.hpp>

namespace metapg {

double CoreSecondsOf(const EvaluationRecord& record) {
  const nlohmann::json j = nlohmann::json::parse(record.result_json, nullptr, false);
  if (!j.is_object() || !j.contains("seeds") || !j["seeds"].is_array()) return -1.0;
  double seconds = 0.0;
  for (const nlohmann::json& seed : j["seeds"]) {
    if (!seed.is_object()) continue;
    for (const char* key : {"train_seconds", "eval_seconds"}) {
      if (seed.contains(key) && seed[key].is_number()) seconds += seed[key].get<double>();
    }
  }
  return seconds > 0 ? seconds : -1.0;
}

}  // namespace metapg
