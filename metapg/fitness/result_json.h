#pragma once

// A candidate's full evaluation as JSON: the fitness tuple, every seed's scores, status and
// reason, timings, per-episode training diagnostics and every evaluation return, labelled
// with the configuration it was earned on.

#include <nlohmann/json.hpp>

#include "metapg/fitness/candidate.h"

namespace metapg {

nlohmann::json CandidateResultToJson(const CandidateResult& result,
                                     const CandidateOptions& options);

}  // namespace metapg
