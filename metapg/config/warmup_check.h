#pragma once

// A training that can never leave the replay warm-up trains nothing: no update runs, every
// candidate scores its untrained policy, and an evolution's whole population ties. The
// trainer (rl/trainer.cc) waits for max(train.min_replay, learner.batch) transitions in a
// buffer of at most train.replay_capacity, and one seed collects at most train.episodes ×
// the episode length of them (fewer where an episode can end early). The on-policy family
// has no warm-up: always empty there.

#include <string>

#include "metapg/fitness/candidate.h"

namespace metapg {

// Empty when an update can run; else one line naming the keys and their values, e.g.
// "train.episodes = 2 episodes of 200 steps (env.episode_length) collect 400 transitions,
// fewer than the 1000 train.min_replay waits for: no update would ever run (raise
// train.episodes or lower train.min_replay)".
std::string NeverLearnsReason(const CandidateOptions& options);

}  // namespace metapg
