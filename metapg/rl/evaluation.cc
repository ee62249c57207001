#include "metapg/rl/evaluation.h"

#include <cmath>

#include "metapg/core/rng.h"

namespace metapg {

std::vector<std::vector<double>> EvaluateConfigs(const Agent& agent, const std::string& env_name,
                                                 const std::vector<EnvParams>& configs,
                                                 int episodes, const EnvOptions& env_options,
                                                 uint64_t seed) {
  std::vector<EnvInstanceConfig> instances;
  for (size_t c = 0; c < configs.size(); ++c) {
    for (int e = 0; e < episodes; ++e) {
      instances.push_back(Seeded(DeriveSeed({seed, c, static_cast<uint64_t>(e)}), configs[c]));
    }
  }
  const int n = static_cast<int>(instances.size());
  std::unique_ptr<BatchedEnv> env = MakeBatchedEnv(env_name, std::move(instances), env_options);
  std::vector<float> obs(static_cast<size_t>(n) * env->obs_dim());
  std::vector<float> actions(static_cast<size_t>(n) * env->action_dim());
  std::vector<float> rewards(n);
  std::vector<uint8_t> faults(n), truncated(n);
  std::vector<double> returns(n, 0.0);
  std::vector<bool> faulted(n, false);
  ActorWorkspace ws(agent, n);
  env->ResetAll(obs.data());
  for (int t = 0; t < env->episode_length(); ++t) {
    agent.Act(obs.data(), n, ws, actions.data());
    env->Step(actions.data(), {obs.data(), rewards.data(), faults.data(), truncated.data()});
    for (int i = 0; i < n; ++i) {
      returns[i] += rewards[i];
      if (faults[i] != kFaultNone) faulted[i] = true;
    }
  }
  std::vector<std::vector<double>> result(configs.size());
  for (int i = 0; i < n; ++i) result[i / episodes].push_back(faulted[i] ? NAN : returns[i]);
  return result;
}

EvaluationReturns EvaluatePolicy(const Agent& agent, const std::string& env_name,
                                 const PerturbationFamily& family, const EvaluationOptions& options,
                                 uint64_t seed) {
  EvaluationReturns result;
  result.train = EvaluateConfigs(agent, env_name, {family.train}, options.episodes, options.env,
                                 DeriveSeed({seed, HashString("eval-train")}))[0];
  if (!options.sweeps) return result;
  const EnvSpec& spec = FindEnv(env_name).spec;
  for (size_t s = 0; s < family.sweeps.size(); ++s) {
    result.sweeps.push_back(EvaluateConfigs(
        agent, env_name, SweepConfigs(spec, family, family.sweeps[s]), options.episodes,
        options.env, DeriveSeed({seed, HashString("eval-sweep"), s})));
  }
  return result;
}

}  // namespace metapg
