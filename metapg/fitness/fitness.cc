#include "metapg/fitness/fitness.h"

#include <algorithm>
#include <cmath>

namespace metapg {
namespace {

double Mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

double MeanNormalized(const std::vector<double>& returns, const ReturnBounds& bounds) {
  std::vector<double> normalized;
  normalized.reserve(returns.size());
  for (double r : returns) normalized.push_back(NormalizeReturn(r, bounds));
  return Mean(normalized);
}

void MeanAndStd(const std::vector<double>& v, double& mean, double& std) {
  mean = Mean(v);
  double var = 0.0;
  for (double x : v) var += (x - mean) * (x - mean);
  std = v.empty() ? 0.0 : std::sqrt(var / static_cast<double>(v.size()));
}

}  // namespace

double NormalizeReturn(double episode_return, const ReturnBounds& bounds) {
  if (std::isnan(episode_return)) return 0.0;
  const double clipped = std::clamp(episode_return, bounds.min, bounds.max);
  return (clipped - bounds.min) / (bounds.max - bounds.min);
}

SeedScore ScoreSeed(const EvaluationReturns& returns, const ReturnBounds& bounds) {
  SeedScore score;
  score.perf = MeanNormalized(returns.train, bounds);
  std::vector<double> per_sweep;
  for (const auto& sweep : returns.sweeps) {
    std::vector<double> per_config;
    for (const auto& config : sweep) per_config.push_back(MeanNormalized(config, bounds));
    per_sweep.push_back(Mean(per_config));
  }
  score.gen = Mean(per_sweep);
  return score;
}

StabilityAdjusted AdjustForStability(const std::vector<SeedScore>& scores, double kappa) {
  StabilityAdjusted result;
  result.seeds = static_cast<int>(scores.size());
  std::vector<double> perf, gen, sample;
  for (const SeedScore& s : scores) {
    perf.push_back(s.perf);
    gen.push_back(s.gen);
    sample.push_back(s.sample);
  }
  MeanAndStd(perf, result.perf_mean, result.perf_std);
  MeanAndStd(gen, result.gen_mean, result.gen_std);
  MeanAndStd(sample, result.sample_mean, result.sample_std);
  result.perf = result.perf_mean - kappa * result.perf_std;
  result.gen = result.gen_mean - kappa * result.gen_std;
  result.sample = result.sample_mean - kappa * result.sample_std;
  return result;
}

bool ShouldStopEarly(const std::vector<SeedScore>& done, const EarlyStopOptions& options) {
  if (!options.enabled || static_cast<int>(done.size()) < options.first_chunk) return false;
  double sum = 0.0;
  for (const SeedScore& s : done) sum += s.perf;
  return sum / static_cast<double>(done.size()) < options.threshold;
}

}  // namespace metapg
