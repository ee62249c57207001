#pragma once

// When will a candidate's training finish? Seeds train side by side on a fixed number of
// threads, each seed's episodes one after another, and seeds beyond the thread count wait for
// a free thread. Every seed starts with the same number of warm-up episodes (acting only,
// much faster) before its learning episodes. The estimate follows that schedule: each running
// seed's remaining warm-up and learning episodes at the measured paces, then the waiting seeds
// on whichever thread frees first. A plain "elapsed × left / done" misses both the warm-up and
// a last seed that runs alone. Seeds run in chunks for the early stop (candidate.h) are
// treated as one queue, so the estimate can be a little early at a chunk boundary.

#include <cstdint>
#include <map>
#include <vector>

namespace metapg {

class TrainingEta {
 public:
  TrainingEta(int seeds, int episodes_per_seed, int threads);

  // An episode of `seed` ended at `seconds` after the start, with the seed's environment
  // steps and gradient updates so far (EpisodeRecord's totals). An episode counts as learning
  // when most of its steps made an update: the one in which the warm-up ends makes only a
  // few, at the warm-up's pace.
  void EpisodeFinished(uint64_t seed, double seconds, int64_t env_steps, int64_t updates);

  // Seconds from `now` until the last seed's last training episode; negative until a learning
  // episode has been timed (before that the learning pace is unknown).
  double SecondsLeft(double now) const;

 private:
  struct SeedClock {
    int done = 0;
    double last_end = 0.0;          // when its last episode ended (or the seed started)
    double learning_duration = -1;  // moving averages of its episodes' durations
    double warm_up_duration = -1;
    int64_t env_steps = 0;  // totals after its last episode
    int64_t updates = 0;
  };
  // Average over the seeds that have one; negative if none has.
  double MeanPace(double SeedClock::*pace) const;

  int seeds_;
  int episodes_;
  int threads_;
  int warm_up_episodes_ = -1;  // known once a seed has learned
  std::map<uint64_t, SeedClock> clocks_;
  std::vector<double> free_since_;  // when threads became free, for seeds not yet started
};

}  // namespace metapg
