// `metapg store copy` carries an individual's [genome] settings: a tiny evolution with them
// goes from SQLite into PostgreSQL (a server of the binary's own) and back, and every copy
// gives the same individuals, settings and results.

#include <gtest/gtest.h>

#include "metapg/search/evolution.h"
#include "metapg/search/stored_data.h"
#include "metapg/search/tiny_experiment_for_test.h"
#include "metapg/store/postgres_server_for_test.h"
#include "metapg/store/store_copy.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {
namespace {

struct Individual {
  std::string key;
  GenomeValues values;
  bool operator==(const Individual&) const = default;
};

std::vector<Individual> Individuals(const ExperimentConfig& config, ExperimentStore& store) {
  std::vector<Individual> out;
  for (int g = 0; g <= config.evolution.generations; ++g) {
    // a named copy: ranging over a member of a temporary optional would dangle
    const std::optional<ExperimentStore::Generation> saved = store.LoadGeneration(0, g);
    for (int64_t id : saved->population) {
      out.push_back({store.GraphHash(id), LoadStoredGenomeValues(store, id)});
    }
  }
  return out;
}

std::vector<std::tuple<std::string, double, double, GenomeValues>> Summary(
    const std::vector<ParetoEntry>& entries) {
  std::vector<std::tuple<std::string, double, double, GenomeValues>> out;
  for (const ParetoEntry& e : entries) {
    out.emplace_back(e.functional_hash, e.validation.perf, e.validation.gen, e.settings);
  }
  return out;
}

TEST(GenomeStoreTest, StoreCopyCarriesTheSettingsBothWays) {
  const ExperimentConfig config = TinyGenomeExperimentConfig();
  TempDirForTest dir;
  const std::string sqlite = dir.File("run.db");
  std::vector<Individual> individuals;
  std::vector<std::tuple<std::string, double, double, GenomeValues>> results;
  {
    auto store = ExperimentStore::Open(sqlite);
    store->SetMeta("config", ResolvedConfigToml(config));  // as `metapg evolve` starts a run
    InProcessRunner runner(config);
    Evolution evolution(config, *store, runner);
    evolution.Run();
    individuals = Individuals(config, *store);
    results = Summary(evolution.Results());
  }
  int with_other_settings = 0;
  for (const Individual& i : individuals) {
    with_other_settings += i.values != InitialGenomeValues(config);
  }
  ASSERT_GT(with_other_settings, 0);

  PostgresServerForTest server;
  const std::string postgres = server.NewExperiment();
  CopyStore(sqlite, postgres);
  const std::string back = dir.File("back.db");
  CopyStore(postgres, back);
  for (const std::string& location : {postgres, back}) {
    auto store = ExperimentStore::Open(location);
    EXPECT_EQ(Individuals(config, *store), individuals) << location;
    InProcessRunner runner(config);
    Evolution copied(config, *store, runner);
    EXPECT_EQ(Summary(copied.Results()), results) << location;
  }
}

}  // namespace
}  // namespace metapg
