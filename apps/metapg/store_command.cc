// metapg store copy SRC DST: an experiment from one store into a new one, SQLite and
// PostgreSQL in either direction (a run started on a laptop moves to the cluster and back).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "apps/metapg/commands.h"
#include "metapg/store/experiment_store.h"
#include "metapg/store/store_copy.h"

namespace metapg::cli {
namespace {

// An experiment's output directory stands for the store file in it.
std::string StoreLocation(const std::string& given) {
  if (ExperimentStore::IsPostgresLocation(given)) return given;
  if (std::filesystem::is_directory(given)) {
    return (std::filesystem::path(given) / "experiment.db").string();
  }
  return given;
}

}  // namespace

void AddStoreCommand(CLI::App& app) {
  CLI::App* store = app.add_subcommand("store", "experiment stores");
  store->require_subcommand(1);
  auto ends = std::make_shared<std::pair<std::string, std::string>>();
  CLI::App* copy = store->add_subcommand(
      "copy", "copy an experiment into a new store (SQLite file or postgresql:// URI, either way)");
  copy->add_option("src", ends->first,
                   "the store to copy: a file, an experiment's directory, or a URI")
      ->required();
  copy->add_option("dst", ends->second,
                   "the new store: a file that does not exist yet, or a URI of an empty experiment")
      ->required();
  copy->callback([ends] {
    const std::string from = StoreLocation(ends->first);
    const std::string to = StoreLocation(ends->second);
    const StoreRows rows = CopyStore(from, to);
    std::printf("copied %zu graphs, %zu evaluations, %zu jobs and %zu generations from %s to %s\n",
                rows.graphs.size(), rows.evaluations.size(), rows.jobs.size(),
                rows.generations.size(), from.c_str(), to.c_str());
  });
}

}  // namespace metapg::cli
