#include "metapg/fitness/result_json.h"

#include <cmath>

#include "metapg/fitness/training_settings.h"

namespace metapg {
namespace {

using nlohmann::json;

// NaN (a faulted evaluation episode) is not JSON; it is written as null.
json Returns(const std::vector<double>& returns) {
  json out = json::array();
  for (double r : returns) out.push_back(std::isnan(r) ? json(nullptr) : json(r));
  return out;
}

}  // namespace

json CandidateResultToJson(const CandidateResult& result, const CandidateOptions& options) {
  const PerturbationFamily family = ResolveFamily(options.train);
  json settings = json::object();
  for (const SettingInfo& s : TrainingSettings())
    settings[std::string(s.key)] = GetSetting(options, s.key);
  json seeds = json::array();
  for (const SeedOutcome& outcome : result.seeds) {
    const SeedResult& run = outcome.run;
    json episodes = json::array();
    for (const EpisodeRecord& e : run.episodes) {
      episodes.push_back({{"episode", e.episode},
                          {"env_steps", e.env_steps},
                          {"return", e.episode_return},
                          {"policy_loss", e.policy_loss},
                          {"critic_loss", e.critic_loss},
                          {"policy_grad_norm", e.policy_grad_norm},
                          {"policy_entropy", e.policy_entropy},
                          {"updates", e.updates}});
    }
    json sweeps = json::array();
    for (size_t s = 0; s < run.evaluation.sweeps.size() && s < family.sweeps.size(); ++s) {
      json configs = json::array();
      for (size_t c = 0; c < run.evaluation.sweeps[s].size(); ++c) {
        configs.push_back({{"value", family.sweeps[s].values[c]},
                           {"returns", Returns(run.evaluation.sweeps[s][c])}});
      }
      sweeps.push_back({{"name", family.sweeps[s].name},
                        {"param", family.sweeps[s].param},
                        {"configs", configs}});
    }
    seeds.push_back({{"seed", run.seed},
                     {"status", ToString(run.status)},
                     {"reason", run.reason},
                     {"perf", outcome.score.perf},
                     {"gen", outcome.score.gen},
                     {"sample", outcome.score.sample},
                     {"env_steps", run.env_steps},
                     {"updates", run.updates},
                     {"train_seconds", run.train_seconds},
                     {"eval_seconds", run.eval_seconds},
                     {"train_returns", Returns(run.evaluation.train)},
                     {"sweeps", sweeps},
                     {"episodes", episodes}});
  }
  const StabilityAdjusted& f = result.fitness;
  return {{"env", options.train.env},
          {"status", ToString(result.status)},
          {"fitness",
           {{"perf", f.perf},
            {"gen", f.gen},
            {"perf_mean", f.perf_mean},
            {"perf_std", f.perf_std},
            {"gen_mean", f.gen_mean},
            {"gen_std", f.gen_std},
            {"sample", f.sample},
            {"sample_mean", f.sample_mean},
            {"sample_std", f.sample_std},
            {"seeds", f.seeds}}},
          {"diverged_seeds", result.diverged_seeds},
          {"seconds", result.seconds},
          {"settings", settings},
          {"seeds", seeds}};
}

}  // namespace metapg
