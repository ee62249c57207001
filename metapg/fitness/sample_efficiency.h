#pragma once

// f_sample, the optional third objective (paper §4.4 names sample efficiency as a fitness
// metric to add): the normalized area under a seed's training return curve,
//   f_sample = (1/R) Σ_{i<R} NormalizeReturn(return_i),
// over the R training records a seed plans to write (RecordsPerSeed: the replay trainer's
// training episodes, the rollout trainer's iterations, each carrying the mean return of the
// episodes it finished). A curve that climbs early has a larger area than one that reaches the
// same final return late. Records a seed never wrote count as 0; the rollout trainer's leading
// iterations that finished no episode yet (they carry a return of exactly 0) count as 0 too:
// nothing has been earned then. A diverged seed scores 0, like f_perf and f_gen; over seeds it
// is stability-adjusted as they are (Eq. 3, AdjustForStability).

#include <optional>
#include <string_view>
#include <vector>

#include "metapg/env/env_spec.h"  // ReturnBounds
#include "metapg/rl/trainer.h"    // EpisodeRecord

namespace metapg {

// f_sample of one seed; `planned_records` <= 0 gives 0.
double SampleEfficiency(const std::vector<EpisodeRecord>& records, int planned_records,
                        const ReturnBounds& bounds);

// The stability-adjusted f_sample an evaluation's result JSON (result_json.h) records, with
// its mean and std over seeds; nullopt when it records none (written before f_sample existed,
// or a failed evaluation's empty JSON).
struct StoredSample {
  double sample = 0.0, mean = 0.0, std = 0.0;
};
std::optional<StoredSample> StoredSampleOf(std::string_view result_json);

}  // namespace metapg
