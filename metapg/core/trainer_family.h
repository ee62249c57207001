#pragma once

// The two trainer families (DESIGN, turn 3): the replay (off-policy) trainer of the paper and
// the rollout (on-policy) trainer. A config names its family once (train.family); the family
// decides which graph inputs a task offers (metapg/rl/task_inputs.h) and which trainer
// TrainSeed runs (metapg/rl/trainer.cc), nothing else branches on it.

#include <optional>
#include <string_view>

namespace metapg {

enum class TrainerFamily {
  // a replay buffer, updates after every environment step (the paper, ACME's SAC)
  kOffPolicy,
  // rollouts of N environments x T steps, then epochs of minibatches over them (PPO)
  kOnPolicy,
};

// "off_policy" or "on_policy", as the setting train.family writes it.
constexpr std::string_view ToString(TrainerFamily family) {
  return family == TrainerFamily::kOnPolicy ? "on_policy" : "off_policy";
}

inline std::optional<TrainerFamily> TrainerFamilyFromName(std::string_view name) {
  if (name == "off_policy") return TrainerFamily::kOffPolicy;
  if (name == "on_policy") return TrainerFamily::kOnPolicy;
  return std::nullopt;
}

}  // namespace metapg
