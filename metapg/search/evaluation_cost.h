#pragma once

// What an evaluation cost: the core-seconds its seeds took, as the ETAs of the evolution and
// of a tune measure a job.

#include "metapg/store/experiment_store.h"

namespace metapg {

// Its seeds' training and evaluation seconds (result_json, as fitness/result_json.h writes
// it), summed: seeds that ran side by side count each; negative for a failed evaluation,
// which has none.
double CoreSecondsOf(const EvaluationRecord& record);

}  // namespace metapg
