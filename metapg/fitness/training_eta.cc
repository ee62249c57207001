#include "metapg/fitness/training_eta.h"

#include <algorithm>

#include "metapg/core/check.h"

namespace metapg {
namespace {

// Weight of the newest episode in a pace: recent enough to follow a machine that slows down,
// smooth enough not to jump with one episode.
constexpr double kNewest = 0.3;

void Blend(double& average, double value) {
  average = average < 0 ? value : (1 - kNewest) * average + kNewest * value;
}

}  // namespace

TrainingEta::TrainingEta(int seeds, int episodes_per_seed, int threads)
    : seeds_(seeds), episodes_(episodes_per_seed), threads_(std::max(1, std::min(threads, seeds))) {
  METAPG_CHECK(seeds >= 0 && episodes_per_seed >= 0) << "seeds " << seeds;
  // the first seeds start at once, one per thread.
  free_since_.assign(threads_, 0.0);
}

void TrainingEta::EpisodeFinished(uint64_t seed, double seconds, int64_t env_steps,
                                  int64_t updates) {
  auto [it, is_new] = clocks_.try_emplace(seed);
  SeedClock& clock = it->second;
  if (is_new) {
    // a seed starts on the thread that has been free the longest.
    const auto earliest = std::min_element(free_since_.begin(), free_since_.end());
    if (earliest != free_since_.end()) {
      clock.last_end = *earliest;
      free_since_.erase(earliest);
    }
  }
  const bool learning = 2 * (updates - clock.updates) >= env_steps - clock.env_steps;
  clock.env_steps = env_steps;
  clock.updates = updates;
  if (learning && warm_up_episodes_ < 0) warm_up_episodes_ = clock.done;
  Blend(learning ? clock.learning_duration : clock.warm_up_duration, seconds - clock.last_end);
  clock.last_end = seconds;
  if (++clock.done == episodes_) free_since_.push_back(seconds);
}

double TrainingEta::MeanPace(double SeedClock::*pace) const {
  double sum = 0;
  int n = 0;
  for (const auto& [seed, clock] : clocks_) {
    if (clock.*pace >= 0) sum += clock.*pace, ++n;
  }
  return n > 0 ? sum / n : -1.0;
}

double TrainingEta::SecondsLeft(double now) const {
  const double learning = MeanPace(&SeedClock::learning_duration);
  if (learning < 0 || warm_up_episodes_ < 0) return -1.0;
  const double warm_up = std::max(0.0, MeanPace(&SeedClock::warm_up_duration));
  const int warm_up_episodes = std::min(warm_up_episodes_, episodes_);
  auto cost = [&](int done, double learning_pace) {
    const int warm_up_left = std::max(0, warm_up_episodes - done);
    const int learning_left = episodes_ - std::max(done, warm_up_episodes);
    return warm_up_left * warm_up + learning_left * learning_pace;
  };
  // per thread, when it would be free again: running seeds first.
  std::vector<double> busy_until;
  for (const auto& [seed, clock] : clocks_) {
    if (clock.done >= episodes_) continue;
    const double pace = clock.learning_duration >= 0 ? clock.learning_duration : learning;
    busy_until.push_back(std::max(0.0, clock.last_end + cost(clock.done, pace) - now));
  }
  while (static_cast<int>(busy_until.size()) < threads_) busy_until.push_back(0.0);
  const int waiting = seeds_ - static_cast<int>(clocks_.size());
  for (int i = 0; i < waiting; ++i) {
    *std::min_element(busy_until.begin(), busy_until.end()) += cost(0, learning);
  }
  return *std::max_element(busy_until.begin(), busy_until.end());
}

}  // namespace metapg
