#include "metapg/report/blend_curve.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "metapg/core/error.h"

namespace metapg {
namespace {

namespace fs = std::filesystem;

constexpr int kFields = 10;
const char* const kFieldNames[kFields] = {
    "weight",   "functional_hash", "perf",    "gen",   "perf_mean",
    "perf_std", "gen_mean",        "gen_std", "seeds", "place"};

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");  // an empty last field
  return fields;
}

double ParseNumber(const std::string& text, const std::string& where, const char* field) {
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  // nan and inf are what a diverged blend's stability-adjusted score can be: keep them
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    throw InputError(where + ", field " + field + ": expected a number, got '" + text + "'");
  }
  return value;
}

}  // namespace

const char kBlendCurveHeader[] =
    "weight,functional_hash,perf,gen,perf_mean,perf_std,gen_mean,gen_std,seeds,place";

BlendCurve ReadBlendCurve(const std::string& dir) {
  BlendCurve curve;
  curve.dir = dir;
  const fs::path csv_path = fs::path(dir) / "curve.csv";
  std::ifstream csv(csv_path);
  if (!csv) {
    throw InputError(csv_path.string() + ": missing; give a directory `metapg blend --out` wrote");
  }
  std::string line;
  if (!std::getline(csv, line) || line != kBlendCurveHeader) {
    throw InputError(csv_path.string() + " line 1: expected the header '" +
                     std::string(kBlendCurveHeader) + "'");
  }
  for (int number = 2; std::getline(csv, line); ++number) {
    if (line.empty()) continue;
    const std::string where = csv_path.string() + " line " + std::to_string(number);
    const std::vector<std::string> f = SplitCsvLine(line);
    if (f.size() != kFields) {
      throw InputError(where + ": expected " + std::to_string(kFields) +
                       " comma-separated fields (" + kBlendCurveHeader + "), got " +
                       std::to_string(f.size()));
    }
    BlendCurvePoint p;
    p.weight = f[0];
    const double weight = ParseNumber(f[0], where, kFieldNames[0]);
    if (!(weight >= 0 && weight <= 1)) {
      throw InputError(where + ", field weight: expected a number in [0, 1], got '" + f[0] + "'");
    }
    p.hash = f[1];
    double* numbers[] = {&p.perf, &p.gen, &p.perf_mean, &p.perf_std, &p.gen_mean, &p.gen_std};
    for (int i = 0; i < 6; ++i) *numbers[i] = ParseNumber(f[2 + i], where, kFieldNames[2 + i]);
    const double seeds = ParseNumber(f[8], where, kFieldNames[8]);
    if (!(seeds >= 1) || seeds != std::floor(seeds)) {
      throw InputError(where + ", field seeds: expected a whole number ≥ 1, got '" + f[8] + "'");
    }
    p.seeds = static_cast<int>(seeds);
    curve.points.push_back(std::move(p));
  }
  if (curve.points.empty()) throw InputError(csv_path.string() + ": no points after the header");

  const fs::path json_path = fs::path(dir) / "blend.json";
  if (fs::exists(json_path)) {
    std::ifstream in(json_path);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(json_path.string() + ": not JSON (" + e.what() + ")");
    }
    const auto text = [&](const char* key) -> std::string {
      if (!j.contains(key)) return "";
      if (!j[key].is_string())
        throw InputError(json_path.string() + ": '" + key + "' must be a string");
      return j[key].get<std::string>();
    };
    if (!j.is_object()) throw InputError(json_path.string() + ": expected a JSON object");
    curve.a = text("a");
    curve.b = text("b");
    curve.run = text("run");
    curve.config_hash = text("config_hash");
    if (j.contains("overrides")) {
      const nlohmann::json& o = j["overrides"];
      const bool strings = o.is_array() && std::all_of(o.begin(), o.end(),
                                                       [](const auto& x) { return x.is_string(); });
      if (!strings)
        throw InputError(json_path.string() + ": 'overrides' must be a list of strings");
      for (const auto& x : o) curve.overrides.push_back(x.get<std::string>());
    }
  }
  return curve;
}

std::string PlaceAgainstFront(double perf, double gen, const std::vector<ParetoEntry>& front) {
  bool dominated = false, dominates = false;
  for (const ParetoEntry& e : front) {
    if (!e.on_front) continue;
    const double p = e.validation.perf, g = e.validation.gen;
    if (p >= perf && g >= gen && (p > perf || g > gen)) dominated = true;
    if (perf >= p && gen >= g && (perf > p || gen > g)) dominates = true;
  }
  if (dominates) return "beyond";
  return dominated ? "behind" : "on";
}

std::string PlaceAgainstFront(const BlendCurvePoint& point, const std::vector<ParetoEntry>& front) {
  for (const ParetoEntry& e : front) {
    if (e.on_front && e.functional_hash == point.hash) return "on";
  }
  return PlaceAgainstFront(point.perf, point.gen, front);
}

}  // namespace metapg
