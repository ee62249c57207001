#pragma once

// Crowded binary tournament for parent selection (Deb et al. 2002's crowded-comparison
// operator; the same rule as pagmo's detail::mo_tournament_selection_impl, which libpagmo
// does not export): lower rank wins, then higher crowding, then a fair coin flip.

#include <cstddef>
#include <vector>

#include "metapg/core/rng.h"

namespace metapg {

// The winner of i against j. Crowding compares NaN-safely (NaN loses to any number) and
// two +inf are a tie, so the coin decides.
size_t CrowdedCompare(size_t i, size_t j, const std::vector<size_t>& rank,
                      const std::vector<double>& crowding, Rng& rng);

// Draws two distinct individuals uniformly (the same one when there is only one) and
// returns the index of the winner. rank and crowding come from RankAndCrowding.
size_t CrowdedTournament(const std::vector<size_t>& rank, const std::vector<double>& crowding,
                         Rng& rng);

}  // namespace metapg
