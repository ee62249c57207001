// The PostgreSQL backend's own behaviour (the server's clock, fencing tokens, experiments as
// schemas, reconnecting), and the backend that metapg_store_postgres_test runs the shared
// store suites on. The server is a real one, started by the test (postgres_server_for_test.h).

#include "metapg/store/postgres_experiment_store.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "metapg/core/error.h"
#include "metapg/store/damaged_store.h"
#include "metapg/store/postgres.h"
#include "metapg/store/store_backends_for_test.h"

namespace metapg {

std::vector<std::string> StoreBackendsForTest() { return {"postgres"}; }

namespace {

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

EvaluationRecord Result(const std::string& hash, double perf) {
  EvaluationRecord record;
  record.functional_hash = hash;
  record.perf = perf;
  record.result_json = "{}";
  return record;
}

// A store with one queued job of hash "h".
std::unique_ptr<ExperimentStore> StoreWithOneJob(const std::string& location,
                                                 ExperimentStore::Clock clock = {}) {
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(location, std::move(clock));
  const int64_t g = store->PutGraph("{\"g\":1}", "h", true, "");
  store->EnqueueJob("h", EvaluationPhase::kTrain, g);
  return store;
}

TEST(PostgresStoreTest, AUriOpensThePostgresBackendInTheNamedSchema) {
  const std::string location = SharedPostgresServer().Experiment("named_run");
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(location);
  auto* postgres = dynamic_cast<PostgresExperimentStore*>(store.get());
  ASSERT_NE(postgres, nullptr);
  EXPECT_EQ(postgres->schema(), "named_run");
  EXPECT_EQ(store->path(), location);
  EXPECT_EQ(store->GetMeta("schema_version"), std::to_string(ExperimentStore::kSchemaVersion));
}

TEST(PostgresStoreTest, ExperimentsAreSchemasOfOneDatabase) {
  PostgresServerForTest& server = SharedPostgresServer();
  {
    std::unique_ptr<ExperimentStore> a = ExperimentStore::Open(server.Experiment("exp_a"));
    std::unique_ptr<ExperimentStore> b = ExperimentStore::Open(server.Experiment("exp_b"));
    a->SetMeta("k", "a");
    b->SetMeta("k", "b");
    a->PutGraph("{}", "ha", true, "");
    EXPECT_EQ(b->PutGraph("{}", "ha", true, ""), 1) << "ids are per experiment";
  }
  EXPECT_EQ(ExperimentStore::Open(server.Experiment("exp_a"))->GetMeta("k"), "a");
  EXPECT_EQ(ExperimentStore::Open(server.Experiment("exp_b"))->GetMeta("k"), "b");
  // without experiment=, the schema is "metapg"
  auto plain = ExperimentStore::Open(server.uri());
  EXPECT_EQ(dynamic_cast<PostgresExperimentStore&>(*plain).schema(), "metapg");
  EXPECT_EQ(plain->GetMeta("k"), std::nullopt);
}

TEST(PostgresStoreTest, LeasesAreJudgedByTheServersClock) {
  std::unique_ptr<ExperimentStore> store =
      StoreWithOneJob(SharedPostgresServer().NewExperiment());  // no test clock
  std::optional<Job> job = store->ClaimJob("w", 2);
  ASSERT_TRUE(job.has_value());
  // the server runs on this machine, so its clock is this one's within a second
  EXPECT_NEAR(job->lease_expiry, WallSeconds() + 2, 1.0);
  // poll until the server expires it (bounded by count), and check by this clock, read
  // after each call, that it never expired early: however loaded the machine, a late read
  // only makes the check easier, never a false failure
  bool expired = false;
  for (int i = 0; i < 200 && !expired; ++i) {
    const int n = store->ExpireLeases(3);
    const double now = WallSeconds();
    if (n == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    EXPECT_EQ(n, 1);
    EXPECT_GE(now, job->lease_expiry - 1.0) << "the lease expired early";
    expired = true;
  }
  ASSERT_TRUE(expired) << "the lease never expired";
  EXPECT_FALSE(store->RenewLease(job->id, "w", 10));
  EXPECT_EQ(store->CountJobs().queued, 1);
}

TEST(PostgresStoreTest, AStaleClaimIsFencedOutEvenUnderTheSameWorkerName) {
  double now = 1000;
  std::unique_ptr<ExperimentStore> store =
      StoreWithOneJob(SharedPostgresServer().NewExperiment(), [&] { return now; });
  std::optional<Job> first = store->ClaimJob("node1:worker", 10);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->claim, 1);
  now += 11;  // frozen past its lease
  EXPECT_EQ(store->ExpireLeases(3), 1);
  std::optional<Job> second = store->ClaimJob("node1:worker", 10);  // e.g. a restarted worker
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->id, first->id);
  EXPECT_EQ(second->claim, 2);
  EXPECT_FALSE(store->RenewClaim(first->id, "node1:worker", first->claim, 10, 0.5));
  EXPECT_FALSE(store->CompleteClaim(first->id, "node1:worker", first->claim, Result("h", 1)));
  EXPECT_FALSE(store->FailClaim(first->id, "node1:worker", first->claim, "stale", 3));
  EXPECT_FALSE(store->ReleaseClaim(first->id, "node1:worker", first->claim));
  EXPECT_EQ(store->FindEvaluation("h", EvaluationPhase::kTrain), std::nullopt);
  EXPECT_TRUE(store->RenewClaim(second->id, "node1:worker", second->claim, 10, 0.5));
  EXPECT_TRUE(store->CompleteClaim(second->id, "node1:worker", second->claim, Result("h", 2)));
  ASSERT_EQ(store->AllEvaluations(EvaluationPhase::kTrain).size(), 1u);
  EXPECT_EQ(store->FindEvaluation("h", EvaluationPhase::kTrain)->perf, 2);
}

TEST(PostgresStoreTest, AServerRestartIsRiddenOutAndTheLeaseSurvives) {
  PostgresServerForTest& server = SharedPostgresServer();
  const std::string location = server.NewExperiment();
  std::unique_ptr<ExperimentStore> store = StoreWithOneJob(location);
  std::optional<Job> job = store->ClaimJob("w", 600);
  ASSERT_TRUE(job.has_value());
  server.Restart();  // every connection drops
  EXPECT_TRUE(store->RenewClaim(job->id, "w", job->claim, 600, 0.5));
  EXPECT_TRUE(store->CompleteClaim(job->id, "w", job->claim, Result("h", 1)));
  EXPECT_EQ(store->CountJobs().done, 1);
  EXPECT_EQ(ExperimentStore::Open(location)->AllEvaluations(EvaluationPhase::kTrain).size(), 1u);
}

TEST(PostgresStoreTest, APasswordInTheUriIsRefusedWithoutEchoingIt) {
  for (const std::string uri : {"postgresql://me:s3cret@db.example/metapg",
                                "postgresql://db.example/metapg?password=s3cret"}) {
    try {
      ExperimentStore::Open(uri);
      FAIL() << "expected an InputError for " << uri;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find("s3cret"), std::string::npos) << message;
      EXPECT_NE(message.find("pgpass"), std::string::npos) << message;
    }
  }
}

TEST(PostgresStoreTest, AnExperimentNameThatIsNotPlainIsInputErrorNamingIt) {
  try {
    ExperimentStore::Open(SharedPostgresServer().Experiment("Bad\";drop"));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Bad\";drop"), std::string::npos) << e.what();
  }
}

TEST(PostgresStoreTest, AnUnreachableServerIsInputErrorNamingTheLocation) {
  const std::string location = "postgresql:///postgres?host=/nonexistent/socket&user=metapg";
  try {
    ExperimentStore::Open(location);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(location), std::string::npos) << e.what();
  }
}

TEST(PostgresStoreTest, OtherSchemaVersionOrForeignSchemaIsInputError) {
  PostgresServerForTest& server = SharedPostgresServer();
  ExperimentStore::Open(server.Experiment("old_version"));
  const pg::Location where = pg::ParseLocation(server.Experiment("old_version"));
  pg::Connection conn = pg::Connection::Open(where.conninfo, where.schema, where.display);
  conn.Exec("UPDATE meta SET value = '999' WHERE key = 'schema_version'");
  try {
    ExperimentStore::Open(server.Experiment("old_version"));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("999"), std::string::npos) << e.what();
  }
  conn.Exec("CREATE SCHEMA someone_else");
  conn.Exec("CREATE TABLE someone_else.people(name TEXT)");
  EXPECT_THROW(ExperimentStore::Open(server.Experiment("someone_else")), ForeignStoreError);
}

TEST(PostgresStoreTest, GraphTextsOfManyKilobytesAreDeduplicated) {
  std::unique_ptr<ExperimentStore> store =
      ExperimentStore::Open(SharedPostgresServer().NewExperiment());
  const std::string big = "{\"nodes\":\"" + std::string(100'000, 'x') + "\"}";
  const int64_t id = store->PutGraph(big, "hbig", true, "");
  EXPECT_EQ(store->PutGraph(big, "hbig", true, ""), id);
  EXPECT_EQ(store->GraphJson(id), big);
}

}  // namespace
}  // namespace metapg
