#include "metapg/env/external_env.h"

#include <cmath>

namespace metapg {

std::vector<uint64_t> ExternalEnv::Seeds(const std::vector<EnvInstanceConfig>& instances) {
  std::vector<uint64_t> seeds;
  for (const EnvInstanceConfig& instance : instances) seeds.push_back(instance.seed);
  return seeds;
}

ExternalEnv::ExternalEnv(EnvSpec spec, std::vector<EnvInstanceConfig> instances, int episode_length)
    : BatchedEnv(std::move(spec), instances, episode_length), seeds_(Seeds(instances)) {
  seeded_.assign(seeds_.size(), 0);
  broken_.assign(seeds_.size(), 0);
  action_.resize(static_cast<size_t>(action_dim()));
}

void ExternalEnv::Fail(int instance, std::string message, float* obs) {
  broken_[instance] = 1;
  RecordEnvError(spec().name + ": " + message);
  for (int k = 0; k < obs_dim(); ++k) obs[k] = 0.0f;
}

void ExternalEnv::Reset(int instance, float* obs) {
  MarkReset(instance);
  broken_[instance] = 0;
  std::string error;
  const bool first = !seeded_[instance];
  seeded_[instance] = 1;
  if (!ResetInstance(instance, seeds_[instance], first, obs, error)) {
    Fail(instance, "reset: " + error, obs);
  }
}

void ExternalEnv::Step(const float* actions, const StepOutput& out) {
  CheckSteppable(out);
  const bool discrete = spec().action_space == ActionSpace::kDiscrete;
  for (int i = 0; i < num_instances(); ++i) {
    uint8_t faults = kFaultNone;
    float* obs = out.obs + static_cast<size_t>(i) * obs_dim();
    const float* action = actions + static_cast<size_t>(i) * action_dim();
    if (discrete) {
      action_[0] =
          static_cast<float>(SanitizeDiscreteAction(action[0], spec().num_actions, faults));
    } else {
      for (int k = 0; k < action_dim(); ++k) {
        action_[k] = static_cast<float>(SanitizeAction(action[k], faults));
      }
    }
    double reward = 0.0;
    bool terminal = false;
    if (broken_[i]) {
      faults |= kFaultEnvError;
      for (int k = 0; k < obs_dim(); ++k) obs[k] = 0.0f;
    } else {
      std::string error;
      if (!StepInstance(i, action_.data(), obs, reward, terminal, error)) {
        Fail(i, "step: " + error, obs);
        faults |= kFaultEnvError;
        terminal = false;
        reward = 0.0;
      } else if (terminal && !spec().can_terminate) {
        Fail(i, "step: reported a termination, but the task declares it never terminates", obs);
        faults |= kFaultEnvError;
        terminal = false;
      }
    }
    bool finite = std::isfinite(reward);
    for (int k = 0; k < obs_dim(); ++k) finite = finite && std::isfinite(obs[k]);
    if (!finite) {
      faults |= kFaultNonFiniteState;
      broken_[i] = 1;
    }
    out.rewards[i] = static_cast<float>(reward);
    out.faults[i] = faults;
    out.truncated[i] = CountStep(i);
    ReportTermination(i, terminal, out);
  }
}

void ExternalEnv::BreakStateForTest(int instance) { broken_[instance] = 1; }

}  // namespace metapg
