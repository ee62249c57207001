#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/metapg/commands.h"

namespace metapg::cli {

void AddGraphCommand(CLI::App& app) {
  CLI::App* graph = app.add_subcommand("graph", "show, check and save loss graphs");
  graph->require_subcommand(1);
  CLI::App* show = graph->add_subcommand("show", "print a graph as equations");
  static std::string source;
  show->add_option("graph", source, "graph file, or 'sac'")->required();
  show->callback([] { std::cout << "graph show: not built yet\n"; });
}

}  // namespace metapg::cli
