#include "metapg/config/warmup_check.h"

#include <algorithm>
#include <cstdint>

#include "metapg/env/registry.h"

namespace metapg {

std::string NeverLearnsReason(const CandidateOptions& options) {
  const TrainOptions& train = options.train;
  // the replay's warm-up only: the rollout trainer updates after every rollout (and refuses a
  // budget below one where it starts)
  if (train.trainer == TrainerFamily::kOnPolicy) return "";
  const int64_t min_replay = train.min_replay_size;
  const int64_t batch = train.learner.batch;
  // the trainer waits for a full minibatch even when min_replay is smaller
  const int64_t warm_up = std::max(min_replay, batch);
  const std::string warm_key = min_replay >= batch ? "train.min_replay" : "learner.batch";
  const std::string warm_text = "the " + std::to_string(warm_up) + " " + warm_key +
                                (min_replay >= batch ? " waits for" : " needs");
  const bool own_length = train.env_options.episode_length == 0;
  const int64_t length =
      own_length ? FindEnv(train.env).spec.episode_length : train.env_options.episode_length;
  if (length <= 0) return "";  // unknown ahead of a run: nothing to check
  const int64_t steps = static_cast<int64_t>(train.training_episodes) * length;
  if (steps < warm_up) {
    return "train.episodes = " + std::to_string(train.training_episodes) + " episode" +
           (train.training_episodes == 1 ? "" : "s") + " of " + std::to_string(length) +
           " steps (env.episode_length" + (own_length ? ", " + train.env + "'s own" : "") +
           ") collect " + std::to_string(steps) + " transitions, fewer than " + warm_text +
           ": no update would ever run (raise train.episodes or lower " + warm_key + ")";
  }
  if (train.replay_capacity < warm_up) {
    return "train.replay_capacity = " + std::to_string(train.replay_capacity) +
           " holds fewer transitions than " + warm_text +
           ": no update would ever run (raise train.replay_capacity or lower " + warm_key + ")";
  }
  return "";
}

}  // namespace metapg
