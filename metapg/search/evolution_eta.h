#pragma once

// The evolution's ETA (issue 12): the work left counted in jobs, each at the measured cost of
// a job in core-seconds, spread over the cores a batch of that many jobs can use.
//
// Jobs left: the queued and running jobs of the current batch (a running job by the
// fraction its worker last reported), then every offspring batch not yet made, each of
// `offspring` children less the shares of cache hits and invalid children seen so far, then
// meta-validation. The cost of a job is measured from the seeds' training and evaluation
// seconds in the store (so it is known at once after a resume); before any job has finished
// (generation 0, the warm start alone, minutes to hours at paper scale) it comes from the
// running job's reported progress (JobPace).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace metapg {

// Wall seconds a whole job takes, from how fast the running jobs' reported fractions move.
// Each job's pace is timed between the first and the latest change of its fraction that the
// coordinator saw (a heartbeat lands between two looks, so the error is one look apart).
class JobPace {
 public:
  // The running jobs now, by id, with their fractions done.
  void Observe(const std::vector<std::pair<int64_t, double>>& running, double now);
  // Mean over the jobs seen moving; negative while none has moved twice.
  double SecondsPerJob() const;

 private:
  struct Track {
    double first_time = -1, first_fraction = 0;  // at the first change seen
    double last_time = -1, last_fraction = 0;    // at the latest change seen
    double seen_fraction = -1;                   // at the latest look
  };
  std::map<int64_t, Track> tracks_;
};

struct EtaInputs {
  // the plan
  int offspring = 0;               // children per generation
  int validation_jobs = 0;         // still to be made for meta-validation (0 once it runs)
  int offspring_batches_left = 0;  // generations (of every repeat) whose children are unmade
  bool validate_all = false;       // meta-validation covers every distinct algorithm trained
  // where the run is
  bool validating = false;
  int queued = 0;                         // jobs of the current batch
  std::vector<double> running_fractions;  // its running jobs, fraction done
  // what the store says so far
  int children = 0, cache_hits = 0, invalid = 0;
  int train_jobs = 0;  // distinct algorithms meta-trained (and queued) so far
  // measured costs, core-seconds per job; negative while unknown
  double train_job_core_seconds = -1;
  double validation_job_core_seconds = -1;
  // when no job has finished: wall seconds per job from the running job's progress
  double running_job_seconds = -1;
  int train_seeds = 1, validation_seeds = 1;  // a lone job trains its seeds side by side
  int cores = 1;
};

// Seconds to the end of the run; negative while no cost is known.
double EstimateSecondsLeft(const EtaInputs& in);

// A status line's ETA, for people: "?" while unknown (negative or not finite), else the two
// largest units, truncated: "45 s", "12 min 5 s", "3 h 20 min", "891 d 4 h".
std::string FormatEta(double seconds);

// One line for the start of a run whose ETA passes a day: the core-hours left at this pace
// (the ETA times the cores it was estimated for) and where to spread them (docs/CLUSTER.md).
// Empty for a day or less, or an unknown ETA.
std::string LongRunNote(double eta_seconds, int cores);

// Wall seconds for `jobs` jobs of `core_seconds` each on `cores` workers: a batch smaller than
// the cores still spreads each job's seeds over the idle ones (the workers do), no further.
double BatchSeconds(double jobs, double core_seconds, int seeds, int cores);

}  // namespace metapg
