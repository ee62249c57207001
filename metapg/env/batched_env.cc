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
                {kFaultSimWarning, "sim_warning"},
                {kFaultBadActionIndex, "bad_action_index"},
                {kFaultEnvError, "env_error"}};
  std::string text;
  for (const auto& entry : kNames) {
    if (!(faults & entry.bit)) continue;
    if (!text.empty()) text += '|';
    text += entry.name;
  }
  if ((faults & kFaultEnvError) && !LastEnvError().empty()) text += " (" + LastEnvError() + ")";
  return text;
}

namespace {
thread_local std::string last_env_error;
}  // namespace

void RecordEnvError(std::string message) { last_env_error = std::move(message); }

const std::string& LastEnvError() { return last_env_error; }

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
  terminated_.assign(instances.size(), 0);
  if (spec_.action_space == ActionSpace::kDiscrete) {
    METAPG_CHECK(spec_.action_dim == 1 && spec_.num_actions > 0)
        << spec_.name << ": a discrete task has action_dim 1 and num_actions > 0";
  } else {
    METAPG_CHECK(spec_.num_actions == 0) << spec_.name << ": num_actions is for discrete tasks";
  }
}

void BatchedEnv::ResetAll(float* obs) {
  for (int i = 0; i < num_instances(); ++i) Reset(i, obs + static_cast<size_t>(i) * obs_dim());
}

void BatchedEnv::CheckSteppable(const StepOutput& out) const {
  METAPG_CHECK(out.obs != nullptr && out.rewards != nullptr && out.faults != nullptr &&
               out.truncated != nullptr)
      << spec_.name << ": Step needs obs, rewards, faults and truncated buffers";
  METAPG_CHECK(!spec_.can_terminate || out.terminated != nullptr)
      << spec_.name << " can terminate: Step needs a terminated buffer";
  for (size_t i = 0; i < elapsed_.size(); ++i) {
    METAPG_CHECK(elapsed_[i] >= 0 && elapsed_[i] < episode_length_)
        << spec_.name << " instance " << i << " has elapsed " << elapsed_[i] << " of "
        << episode_length_ << " steps: Reset it before stepping";
    METAPG_CHECK(!terminated_[i]) << spec_.name << " instance " << i << " terminated after "
                                  << elapsed_[i] << " steps: Reset it before stepping";
  }
}

}  // namespace metapg
