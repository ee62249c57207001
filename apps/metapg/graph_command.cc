// metapg graph show|dot|check|save|export: inspect loss graphs and the warm start, and export
// them as PyTorch code.

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/metapg/commands.h"
#include "metapg/core/error.h"
#include "metapg/export/pytorch_export.h"
#include "metapg/graph/dot_printer.h"
#include "metapg/graph/equation_printer.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/functional_hash.h"

namespace metapg::cli {
namespace {

struct GraphArgs {
  std::string source;  // a warm-start name or a graph file
  std::string path;    // output file for save and export
  std::string format = "pytorch";
  int max_size = kDefaultMaxGraphSize;
  uint64_t seed = 0;
  bool dead_nodes = false;
};

// A warm-start name (IsWarmStartName) or the path of a graph file.
Graph LoadGraphArg(const GraphArgs& args) {
  if (IsWarmStartName(args.source)) {
    return WarmStart(args.source, args.max_size, args.seed);
  }
  return LoadGraphFile(args.source);
}

void AddSourceOptions(CLI::App* command, GraphArgs& args) {
  command
      ->add_option("graph", args.source,
                   "a graph file, or a warm start: 'sac', or 'sac_done' for a task that can "
                   "terminate; for discrete actions 'sac_discrete', 'dqn', 'dqn_clipped', "
                   "'dqn_reg'; on-policy (train.family=on_policy) 'ppo', 'a2c' (discrete) and "
                   "'ppo_continuous'")
      ->required();
  command->add_option("--max-size", args.max_size, "pad the warm start to this many nodes")
      ->check(CLI::PositiveNumber);
  command->add_option("--seed", args.seed, "seed of the warm start's padding");
}

}  // namespace

void AddGraphCommand(CLI::App& app) {
  CLI::App* graph = app.add_subcommand("graph", "show, check, save and export loss graphs");
  graph->require_subcommand(1);
  auto args = std::make_shared<GraphArgs>();

  CLI::App* show = graph->add_subcommand("show", "print a graph as equations");
  AddSourceOptions(show, *args);
  show->callback([args] { std::cout << PrintEquations(LoadGraphArg(*args)); });

  CLI::App* dot = graph->add_subcommand("dot", "print a graph as Graphviz DOT");
  AddSourceOptions(dot, *args);
  dot->add_flag("--dead-nodes", args->dead_nodes, "also draw nodes that reach no output, greyed");
  dot->callback([args] {
    std::cout << PrintDot(LoadGraphArg(*args),
                          {.include_dead_nodes = args->dead_nodes, .highlighted = {}});
  });

  CLI::App* check = graph->add_subcommand(
      "check", "validate a graph and print its functional hash; exit 1 if it cannot train");
  AddSourceOptions(check, *args);
  check->callback([args] {
    const Graph graph = LoadGraphArg(*args);
    const Graph pruned = Prune(graph);
    const FunctionalHash hash = ComputeFunctionalHash(graph);
    std::cout << "nodes " << graph.size() << " ("
              << pruned.size() - pruned.num_inputs() - kNumOutputs
              << " operations reach an output)\n";
    if (!hash.valid) {
      std::cout << "invalid: " << hash.reason << "\n";
      std::exit(1);
    }
    std::cout << "hash " << hash.hex() << "\n";
  });

  CLI::App* save = graph->add_subcommand("save", "write a warm start as a graph file");
  AddSourceOptions(save, *args);
  save->add_option("file", args->path, "where to write the graph")->required();
  save->callback([args] {
    SaveGraphFile(LoadGraphArg(*args), args->path);
    std::cout << "wrote " << args->path << "\n";
  });

  CLI::App* export_command = graph->add_subcommand(
      "export", "write a graph's two losses as code: a PyTorch function (docs/EXPORT.md)");
  AddSourceOptions(export_command, *args);
  export_command->add_option("--format", args->format, "the code to write")
      ->check(CLI::IsMember({"pytorch"}))
      ->capture_default_str();
  export_command->add_option("--out", args->path, "write to this file instead of stdout");
  export_command->callback([args] {
    const std::string code = ExportPytorch(LoadGraphArg(*args), {.source = args->source});
    if (args->path.empty()) {
      std::cout << code;
      return;
    }
    std::ofstream out(args->path, std::ios::binary);
    out << code;
    out.close();
    if (!out) throw InputError(args->path + ": cannot write the exported code");
    std::cout << "wrote " << args->path << "\n";
  });
}

}  // namespace metapg::cli
