#pragma once

// An individual of an evolution with a [genome] table (metapg/config/genome_config.h): a
// graph and one value of each genome setting. Its cache key is the graph's functional hash
// and those values together, so the same graph with other settings is trained on its own,
// and the same graph with the same settings is found in the store. In the store it is one
// graph row whose text is a genome payload (the graph and its settings) and whose hash is the
// key; a worker trains it with the settings applied. Without [genome], an individual is its
// graph: the key is the functional hash and the row the graph's JSON, as before.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "metapg/config/experiment_config.h"

namespace metapg {

// (setting, value) in the order of the [genome] table, values as GetSetting writes them.
using GenomeValues = std::vector<std::pair<std::string, std::string>>;

// Where every individual of P0 starts: each genome setting's [training] value; empty without
// a [genome] table.
GenomeValues InitialGenomeValues(const ExperimentConfig& config);

// The functional hash alone for no values (and for an invalid graph's empty hash), else
// "HASH-XXXXXXXX": the hash, then 8 hex digits of the values.
std::string GenomeKey(std::string_view functional_hash, const GenomeValues& values);

// The graph row's text: `graph_json` itself for no values, else
// {"kind": "genome", "graph": {...}, "settings": [[key, value], ...]} (deterministic text).
std::string GenomePayload(std::string_view graph_json, const GenomeValues& values);

struct StoredGenome {
  std::string graph_json;
  GenomeValues values;  // empty for a plain graph row
};
// Either form of row; an InputError naming `what` when a genome payload is malformed.
StoredGenome ParseGenomePayload(std::string_view text, std::string_view what);

// The config an individual trains with: `config` with the values applied to [training].
ExperimentConfig WithGenomeValues(const ExperimentConfig& config, const GenomeValues& values);

// "agent.learning_rate = 0.001\nlearner.reward_scale = 5\n", as equations print beside the
// graph's; empty for no values.
std::string GenomeSettingsLines(const GenomeValues& values);

// "agent.learning_rate=0.001 learner.reward_scale=5"; empty for no values.
std::string GenomeValuesText(const GenomeValues& values);

}  // namespace metapg
