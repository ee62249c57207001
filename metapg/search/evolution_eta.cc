#include "metapg/search/evolution_eta.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace metapg {

void JobPace::Observe(const std::vector<std::pair<int64_t, double>>& running, double now) {
  std::map<int64_t, Track> kept;
  for (const auto& [id, fraction] : running) {
    Track track = tracks_.count(id) ? tracks_[id] : Track{};
    if (track.seen_fraction >= 0 && fraction > track.seen_fraction) {
      if (track.first_time < 0) {
        track.first_time = now;
        track.first_fraction = fraction;
      }
      track.last_time = now;
      track.last_fraction = fraction;
    }
    track.seen_fraction = fraction;
    kept[id] = track;
  }
  // finished jobs drop out; their cost is measured from the store from then on
  tracks_ = std::move(kept);
}

double JobPace::SecondsPerJob() const {
  double sum = 0;
  int n = 0;
  for (const auto& [id, t] : tracks_) {
    if (t.last_time > t.first_time && t.last_fraction > t.first_fraction) {
      sum += (t.last_time - t.first_time) / (t.last_fraction - t.first_fraction);
      ++n;
    }
  }
  return n > 0 ? sum / n : -1.0;
}

std::string FormatEta(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) return "?";
  // beyond ~3e7 years an estimate says nothing more, and int64 must not overflow
  const int64_t s = static_cast<int64_t>(std::min(seconds, 1e15));
  constexpr int64_t kMinute = 60, kHour = 60 * kMinute, kDay = 24 * kHour;
  const auto two = [](int64_t big, const char* big_unit, int64_t small, const char* small_unit) {
    return std::to_string(big) + " " + big_unit + " " + std::to_string(small) + " " + small_unit;
  };
  if (s < kMinute) return std::to_string(s) + " s";
  if (s < kHour) return two(s / kMinute, "min", s % kMinute, "s");
  if (s < kDay) return two(s / kHour, "h", s % kHour / kMinute, "min");
  return two(s / kDay, "d", s % kDay / kHour, "h");
}

std::string LongRunNote(double eta_seconds, int cores) {
  constexpr double kDay = 24 * 3600;
  if (!(eta_seconds > kDay) || !std::isfinite(eta_seconds)) return "";
  cores = std::max(1, cores);
  char line[320];
  std::snprintf(line, sizeof line,
                "note: at this pace the run needs about %.0f core-hours more (ETA %s on %d "
                "core%s); docs/CLUSTER.md runs it on workers of many machines",
                eta_seconds * cores / 3600, FormatEta(eta_seconds).c_str(), cores,
                cores == 1 ? "" : "s");
  return line;
}

double BatchSeconds(double jobs, double core_seconds, int seeds, int cores) {
  if (jobs <= 0) return 0.0;
  const double parallel = std::clamp(jobs * std::max(1, seeds), 1.0, static_cast<double>(cores));
  return jobs * core_seconds / parallel;
}

double EstimateSecondsLeft(const EtaInputs& in) {
  const int cores = std::max(1, in.cores);
  const int running = static_cast<int>(in.running_fractions.size());
  double running_left = 0;  // in jobs
  for (double f : in.running_fractions) running_left += 1.0 - std::clamp(f, 0.0, 1.0);
  const double current_jobs = in.queued + running_left;

  double train_cost = in.train_job_core_seconds;
  if (train_cost <= 0 && in.running_job_seconds > 0) {
    // no job finished yet: the running one's pace, times the cores it trains on (a lone job
    // with nothing queued spreads its seeds over the idle workers' cores)
    const int threads = in.queued == 0 ? 1 + std::max(0, cores - running) : 1;
    train_cost = in.running_job_seconds * std::min(std::max(1, in.train_seeds), threads);
  }
  const double seeds_ratio = static_cast<double>(in.validation_seeds) / std::max(1, in.train_seeds);
  double validation_cost = in.validation_job_core_seconds;
  if (validation_cost <= 0 && train_cost > 0) validation_cost = train_cost * seeds_ratio;
  if (in.validating) {
    if (validation_cost <= 0) return current_jobs > 0 ? -1.0 : 0.0;
    return BatchSeconds(current_jobs, validation_cost, in.validation_seeds, cores);
  }
  if (train_cost <= 0) return -1.0;

  // the children seen so far say how many of a generation's are new
  double new_share = 1.0;
  if (in.children > 0) {
    new_share = std::max(0.0, 1.0 - static_cast<double>(in.cache_hits + in.invalid) / in.children);
  }
  const double new_per_batch = in.offspring * new_share;
  double seconds = BatchSeconds(current_jobs, train_cost, in.train_seeds, cores);
  seconds +=
      in.offspring_batches_left * BatchSeconds(new_per_batch, train_cost, in.train_seeds, cores);
  // "all" validates every distinct algorithm meta-trained, those to come included
  const double validation_jobs = in.validate_all ? 1.0 + in.train_jobs + in.queued + running +
                                                       in.offspring_batches_left * new_per_batch
                                                 : static_cast<double>(in.validation_jobs);
  seconds += BatchSeconds(validation_jobs, validation_cost, in.validation_seeds, cores);
  return seconds;
}

}  // namespace metapg
