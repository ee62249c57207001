#pragma once

// Reading back what metapg wrote into an experiment store: the resolved config, graphs and
// JSON blobs. metapg wrote every one of them well-formed, so one that does not parse means
// the file was changed outside metapg: a DamagedStoreError (bad input with remedies), never
// an internal error.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "metapg/config/experiment_config.h"
#include "metapg/graph/graph.h"
#include "metapg/search/genome.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

// An InputError when the store holds no config (written by `metapg evolve` when the
// experiment starts; read by resume, show and every worker).
ExperimentConfig LoadStoredConfig(ExperimentStore& store);

// The graph of a row, a plain graph or an individual with [genome] settings (genome.h).
Graph LoadStoredGraph(ExperimentStore& store, int64_t graph_id);
// That row's [genome] settings; empty for a plain graph.
GenomeValues LoadStoredGenomeValues(ExperimentStore& store, int64_t graph_id);

// `what` names the blob in the message ("the validation set").
nlohmann::json ParseStoredJson(ExperimentStore& store, const std::string& text,
                               std::string_view what);

}  // namespace metapg
