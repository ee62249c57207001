#pragma once

// Where and with what an experiment ran: the metapg version and the machines, recorded in the
// store's meta table by `metapg evolve` (each start or resume adds its machine once), so a
// report written later, elsewhere, can still say.

#include <nlohmann/json.hpp>
#include <string>

#include "metapg/store/experiment_store.h"

namespace metapg {

// `git describe` of the source tree at build time ("unknown" outside git).
std::string MetapgVersion();

// This machine: {"host", "cpu", "cores", "os"}.
nlohmann::json ThisMachine();

// Records MetapgVersion() under meta "metapg_version" and adds ThisMachine() to the list
// under meta "machines" unless an equal entry is there. Changes nothing the run computes.
void RecordRunEnvironment(ExperimentStore& store);

// The list under meta "machines" (empty for a store written before it was recorded).
nlohmann::json RecordedMachines(ExperimentStore& store);

}  // namespace metapg
