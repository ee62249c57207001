#pragma once

// Each subcommand lives in its own file and registers itself on the root CLI::App here.

#include <string>

namespace CLI {
class App;
}

namespace metapg::cli {

void AddGraphCommand(CLI::App& app);
void AddEnvCommand(CLI::App& app);
void AddTrainCommand(CLI::App& app);
void AddEvolveCommands(CLI::App& app);  // evolve, show, worker
void AddTuneCommand(CLI::App& app);
void AddTransferCommand(CLI::App& app);
void AddHalvingCommand(CLI::App& app);
void AddStoreCommand(CLI::App& app);  // store copy
void AddReportCommand(CLI::App& app);
void AddBlendCommand(CLI::App& app);

// Where `metapg report DIR` and `metapg evolve` write the report: DIR/report.html.
std::string DefaultReportPath(const std::string& dir);

}  // namespace metapg::cli
