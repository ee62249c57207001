#pragma once

// How the project's "N, or 0 for one per core" settings resolve (seed threads, worker
// processes), in one place.

namespace metapg {

// `requested` when positive, else the number of cores of this machine (at least 1).
int CountOrCores(int requested);

}  // namespace metapg
