#pragma once

// Each subcommand lives in its own file and registers itself on the root CLI::App here.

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

}  // namespace metapg::cli
