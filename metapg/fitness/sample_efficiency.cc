#include "metapg/fitness/sample_efficiency.h"

#include <nlohmann/json.hpp>

#include "metapg/fitness/fitness.h"

namespace metapg {

double SampleEfficiency(const std::vector<EpisodeRecord>& records, int planned_records,
                        const ReturnBounds& bounds) {
  if (planned_records <= 0) return 0.0;
  const size_t n = std::min(records.size(), static_cast<size_t>(planned_records));
  size_t i = 0;
  // the rollout trainer's iterations before the first finished episode record exactly 0;
  // the replay trainer's episodes always finish, and a true 0 there is vanishingly rare
  while (i < n && records[i].episode_return == 0.0) ++i;
  double area = 0.0;
  for (; i < n; ++i) area += NormalizeReturn(records[i].episode_return, bounds);
  return area / static_cast<double>(planned_records);
}

std::optional<StoredSample> StoredSampleOf(std::string_view result_json) {
  if (result_json.empty()) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(result_json, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("fitness")) return std::nullopt;
  const nlohmann::json& f = j["fitness"];
  if (!f.is_object() || !f.contains("sample") || !f["sample"].is_number()) return std::nullopt;
  StoredSample s;
  s.sample = f["sample"].get<double>();
  s.mean = f.value("sample_mean", s.sample);
  s.std = f.value("sample_std", 0.0);
  return s;
}

}  // namespace metapg
