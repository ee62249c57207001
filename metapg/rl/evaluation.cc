#include "metapg/rl/evaluation.h"

#include <algorithm>
#include <cmath>

#include "metapg/core/rng.h"

namespace metapg {

namespace {

// MuJoCo instances cost ~3 MB each: a sweep of 30 configurations × 20 episodes runs in
// batches of at most this many.
constexpr int kMaxInstancesPerBatch = 120;

// Runs configs [first, last) × episodes in one batch; appends their returns to `result`.
void EvaluateBatch(const Agent& agent, const std::string& env_name,
                   const std::vector<EnvParams>& configs, size_t first, size_t last, int episodes,
                   const EnvOptions& env_options, uint64_t seed, EvalActions how,
                   std::vector<std::vector<double>>& result) {
  std::vector<EnvInstanceConfig> instances;
  for (size_t c = first; c < last; ++c) {
    for (int e = 0; e < episodes; ++e) {
      instances.push_back(Seeded(DeriveSeed({seed, c, static_cast<uint64_t>(e)}), configs[c]));
    }
  }
  const int n = static_cast<int>(instances.size());
  std::unique_ptr<BatchedEnv> env = MakeBatchedEnv(env_name, std::move(instances), env_options);
  std::vector<float> obs(static_cast<size_t>(n) * env->obs_dim());
  std::vector<float> actions(static_cast<size_t>(n) * env->action_dim());
  std::vector<float> rewards(n);
  std::vector<uint8_t> faults(n), truncated(n), terminated(n);
  std::vector<double> returns(n, 0.0);
  std::vector<bool> faulted(n, false);
  // an episode that terminated is over: its return stops there (the paper's tasks never
  // terminate, so for them every episode runs to the time limit, as before).
  std::vector<bool> done(n, false);
  int running = n;
  ActorWorkspace ws(agent, n);
  // one stream per batch: the batches' composition is fixed, so each episode's noise is too.
  Rng noise_rng(DeriveSeed({seed, HashString("eval-noise"), first}));
  std::vector<float> noise(how == EvalActions::kSample ? actions.size() : 0);
  env->ResetAll(obs.data());
  for (int t = 0; t < env->episode_length() && running > 0; ++t) {
    if (how == EvalActions::kSample) {
      for (float& x : noise) x = static_cast<float>(noise_rng.Normal());
      agent.SampleAction(obs.data(), n, noise.data(), ws, actions.data());
    } else {
      agent.Act(obs.data(), n, ws, actions.data());
    }
    env->Step(actions.data(),
              {obs.data(), rewards.data(), faults.data(), truncated.data(), terminated.data()});
    for (int i = 0; i < n; ++i) {
      if (!done[i]) {
        returns[i] += rewards[i];
        if (faults[i] != kFaultNone) faulted[i] = true;
        if (terminated[i]) {
          done[i] = true;
          --running;
        }
      }
      // the batch steps in lockstep: an instance whose episode terminated starts another
      // (again after each termination) that nobody reads.
      if (terminated[i]) env->Reset(i, obs.data() + static_cast<size_t>(i) * env->obs_dim());
    }
  }
  for (int i = 0; i < n; ++i) {
    result[first + i / episodes].push_back(faulted[i] ? NAN : returns[i]);
  }
}

}  // namespace

std::vector<std::vector<double>> EvaluateConfigs(const Agent& agent, const std::string& env_name,
                                                 const std::vector<EnvParams>& configs,
                                                 int episodes, const EnvOptions& env_options,
                                                 uint64_t seed, EvalActions actions) {
  std::vector<std::vector<double>> result(configs.size());
  const size_t per_batch = std::max<size_t>(1, kMaxInstancesPerBatch / std::max(episodes, 1));
  for (size_t first = 0; first < configs.size(); first += per_batch) {
    const size_t last = std::min(configs.size(), first + per_batch);
    EvaluateBatch(agent, env_name, configs, first, last, episodes, env_options, seed, actions,
                  result);
  }
  return result;
}

EvaluationReturns EvaluatePolicy(const Agent& agent, const std::string& env_name,
                                 const PerturbationFamily& family, const EvaluationOptions& options,
                                 uint64_t seed) {
  EvaluationReturns result;
  EnvOptions env = options.env;
  if (options.episode_length > 0) env.episode_length = options.episode_length;
  result.train = EvaluateConfigs(agent, env_name, {family.train}, options.episodes, env,
                                 DeriveSeed({seed, HashString("eval-train")}), options.actions)[0];
  if (!options.sweeps) return result;
  const EnvSpec& spec = FindEnv(env_name).spec;
  for (size_t s = 0; s < family.sweeps.size(); ++s) {
    result.sweeps.push_back(EvaluateConfigs(
        agent, env_name, SweepConfigs(spec, family, family.sweeps[s]), options.episodes, env,
        DeriveSeed({seed, HashString("eval-sweep"), s}), options.actions));
  }
  return result;
}

}  // namespace metapg
