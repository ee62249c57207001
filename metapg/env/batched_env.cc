#include "metapg/env/batched_env.h"

#include "metapg/core/check.h"

namespace metapg {

std::string DescribeFaults(uint8_t faults) {
  if (faults == kFaultNone) return "none";
  static constexpr struct {
    uint8_t bit;
    const char* name;
  } kNames[] = {{kFaultNonFiniteState, "non_finite_state"},
                {kFaultNonFiniteAction, "non_finite_action"},
                {kFaultBadQpos, "bad_qpos"},
                {kFaultBadQvel, "bad_qvel"},
                {kFaultBadQacc, "bad_qacc"},
                {kFaultSimWarning, "sim_warning"}};
  std::string text;
  for (const auto& entry : kNames) {
    if (!(faults & entry.bit)) continue;
    if (!text.empty()) text += '|';
    text += entry.name;
  }
  return text;
}

BatchedEnv::BatchedEnv(EnvSpec spec, std::vector<EnvInstanceConfig> instances, int episode_length)
    : spec_(std::move(spec)), episode_length_(episode_length) {
  METAPG_CHECK(episode_length_ > 0) << spec_.name;
  METAPG_CHECK(!instances.empty()) << spec_.name << ": a batch needs at least one instance";
  params_.reserve(instances.size());
  rngs_.reserve(instances.size());
  for (EnvInstanceConfig& instance : instances) {
    params_.push_back(std::move(instance.params));
    rngs_.emplace_back(instance.seed);
  }
  elapsed_.assign(instances.size(), -1);
}

void BatchedEnv::ResetAll(float* obs) {
  for (int i = 0; i < num_instances(); ++i) Reset(i, obs + static_cast<size_t>(i) * obs_dim());
}

void BatchedEnv::CheckSteppable() const {
  for (size_t i = 0; i < elapsed_.size(); ++i) {
    METAPG_CHECK(elapsed_[i] >= 0 && elapsed_[i] < episode_length_)
        << spec_.name << " instance " << i << " has elapsed " << elapsed_[i] << " of "
        << episode_length_ << " steps: Reset it before stepping";
  }
}

}  // namespace metapg
