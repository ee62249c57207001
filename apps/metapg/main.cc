// metapg: multi-objective evolution of actor-critic loss functions (MetaPG).

#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/metapg/commands.h"
#include "metapg/core/error.h"
#include "metapg/env/mujoco_errors.h"
#include "metapg/search/failed_evaluations.h"
#include "metapg/search/interrupt.h"

int main(int argc, char** argv) {
  CLI::App app{"metapg: evolve actor-critic loss functions (MetaPG)"};
  app.require_subcommand(1);
  metapg::cli::AddGraphCommand(app);
  metapg::cli::AddEnvCommand(app);
  metapg::cli::AddTrainCommand(app);
  metapg::cli::AddEvolveCommands(app);
  metapg::cli::AddReportCommand(app);
  metapg::cli::AddStoreCommand(app);
  metapg::cli::AddTuneCommand(app);
  metapg::cli::AddTransferCommand(app);
  metapg::cli::AddHalvingCommand(app);
  metapg::cli::AddBlendCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const metapg::Interrupted& e) {
    std::cerr << e.what() << "\n";
    return 130;  // 128 + SIGINT, as a shell reports a process Ctrl-C ended
  } catch (const metapg::FailedEvaluationsError& e) {
    // the table is printed; this line says it holds failures, not scores
    std::cerr << "error: " << e.what() << "\n";
    return metapg::kFailedEvaluationsExitCode;
  } catch (const metapg::MujocoError& e) {
    // the engine failed (out of memory, say) in this process: the machine's, not a bug
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const metapg::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
