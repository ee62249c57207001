#pragma once

// What must match between the coordinator that wrote a store and a worker that joins it
// from another machine, so that every evaluation of an experiment is computed the same way:
// metapg's engine version (bumped when the same config and seed would give other numbers),
// the oneDNN version, the store schema, and the floating-point format.

#include <string>

#include "metapg/store/experiment_store.h"

namespace metapg {

// Bump when a change makes the same config and seed give different numbers.
inline constexpr int kEngineVersion = 1;

// One line, e.g. "metapg engine 1, oneDNN 2.7.3, store schema 2, IEEE-754 binary64".
std::string EngineFingerprint();
// The coordinator records its fingerprint in the store's meta ("engine").
void RecordEngine(ExperimentStore& store);
// A worker refuses, with one line (an InputError), a store whose recorded fingerprint is
// not its own.
void RequireSameEngine(ExperimentStore& store);

}  // namespace metapg
