// A damaged or foreign store file is bad input: opening it (or reading it, when the damage
// is where quick_check cannot see it) is a DamagedStoreError or ForeignStoreError naming
// the file and the remedies, and the file is left byte for byte as it was.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "metapg/core/error.h"
#include "metapg/store/damaged_store.h"
#include "metapg/store/experiment_store.h"
#include "metapg/store/sqlite.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {
namespace {

namespace fs = std::filesystem;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::set<std::string> Listing(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename());
  return names;
}

// A closed store of a few dozen pages: graphs, jobs in every state, evaluations, generations.
std::string MakeStoreBytes(const TempDirForTest& dir) {
  const std::string path = dir.File("source.db");
  {
    std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(path);
    store->SetMeta("config", "[experiment]\npopulation = 4\n");
    std::vector<int64_t> ids;
    for (int i = 0; i < 60; ++i) {
      char hash[17];
      std::snprintf(hash, sizeof hash, "%016x", i + 1);
      const int64_t id = store->PutGraph(
          "{\"g\":" + std::to_string(i) + ",\"pad\":\"" + std::string(900, 'x') + "\"}", hash, true,
          "");
      ids.push_back(id);
      store->EnqueueJob(hash, EvaluationPhase::kTrain, id);
    }
    for (int i = 0; i < 40; ++i) {
      const std::optional<Job> job = store->ClaimJob("w", 60);
      EvaluationRecord record;
      record.functional_hash = job->functional_hash;
      record.result_json = "{\"seeds\":[" + std::string(300, ' ') + "]}";
      if (i % 10 == 9) {
        store->FailJob(job->id, "w", "boom", 1);
      } else {
        store->CompleteJob(job->id, "w", record);
      }
    }
    store->ClaimJob("w", 60);
    store->SaveGeneration(0, 0, ids, "{\"parents\":30}");
  }
  const std::string bytes = ReadFile(path);
  fs::remove(path);
  return bytes;
}

// Opens the file and reads everything the CLI reads; returns the InputError's message, or
// "" when the store opened and read cleanly.
std::string OpenAndReadAll(const std::string& path) {
  try {
    std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(path);
    store->GetMeta("config");
    store->CountJobs();
    store->RunningJobProgress();
    store->AllEvaluations(EvaluationPhase::kTrain);
    store->AllEvaluations(EvaluationPhase::kValidate);
    if (std::optional<int> last = store->LastGeneration(0)) {
      // a named copy: ranging over a member of a temporary optional would dangle
      const std::optional<ExperimentStore::Generation> generation = store->LoadGeneration(0, *last);
      for (int64_t id : generation->population) store->GraphJson(id);
    }
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

class StoreDamageTest : public ::testing::Test {
 protected:
  void SetUp() override { pristine_ = MakeStoreBytes(dir_); }

  // Writes `bytes` as the store, opens it, and checks that it was refused as damaged (or,
  // with `foreign`, as not a store) with the remedies, and that nothing changed on disk.
  void ExpectRefusedUnchanged(const std::string& bytes, bool foreign = false) {
    const std::string path = dir_.File("experiment.db");
    WriteFile(path, bytes);
    const std::set<std::string> before = Listing(dir_.File(""));
    const std::string message = OpenAndReadAll(path);
    EXPECT_EQ(ReadFile(path), bytes) << "the damaged file was modified";
    EXPECT_EQ(Listing(dir_.File("")), before) << "files were left beside it";
    ASSERT_FALSE(message.empty()) << "a damaged store opened and read without an error";
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.rfind(path, 0), 0u) << message;
    EXPECT_NE(message.find(foreign ? "not a metapg experiment store" : "store is damaged"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("sqlite3 " + path + " .recover"), std::string::npos) << message;
    EXPECT_NE(message.find("a copy"), std::string::npos) << message;
    EXPECT_NE(message.find("re-run"), std::string::npos) << message;
    fs::remove(path);
  }

  TempDirForTest dir_;
  std::string pristine_;
};

TEST_F(StoreDamageTest, PristineCopyOpens) {
  const std::string path = dir_.File("experiment.db");
  WriteFile(path, pristine_);
  EXPECT_EQ(OpenAndReadAll(path), "");
}

TEST_F(StoreDamageTest, TruncatedToHalfIsRefusedUnchanged) {
  ExpectRefusedUnchanged(pristine_.substr(0, pristine_.size() / 2));
}

TEST_F(StoreDamageTest, TruncatedTo100BytesIsRefusedUnchanged) {
  ExpectRefusedUnchanged(pristine_.substr(0, 100));
}

TEST_F(StoreDamageTest, TruncatedInsideTheHeaderIsRefusedUnchanged) {
  ExpectRefusedUnchanged(pristine_.substr(0, 10));
  ExpectRefusedUnchanged(pristine_.substr(0, 40));
}

TEST_F(StoreDamageTest, TruncatedAtEveryPageIsRefusedUnchanged) {
  constexpr size_t kPage = 4096;
  for (size_t size = kPage; size < pristine_.size(); size += kPage) {
    SCOPED_TRACE("truncated to " + std::to_string(size) + " bytes");
    ExpectRefusedUnchanged(pristine_.substr(0, size));
  }
}

TEST_F(StoreDamageTest, OverwrittenPageHeadersAreRefusedUnchanged) {
  constexpr size_t kPage = 4096;
  // page 1 after the file header, then the start of every other page
  for (size_t offset = 100; offset < pristine_.size(); offset = (offset / kPage + 1) * kPage) {
    SCOPED_TRACE("16 bytes overwritten at " + std::to_string(offset));
    std::string bytes = pristine_;
    bytes.replace(offset, 16, std::string(16, '\xa5'));
    ExpectRefusedUnchanged(bytes);
  }
}

TEST_F(StoreDamageTest, OverwrittenBytesAnywhereNeverGiveAnInternalError) {
  // damage inside a row's text can pass quick_check: then the store opens, and whatever
  // reading it finds is bad input too, never a crash or an InternalError
  const std::string path = dir_.File("experiment.db");
  for (size_t offset = 0; offset + 16 <= pristine_.size(); offset += 509) {
    SCOPED_TRACE("16 bytes overwritten at " + std::to_string(offset));
    std::string bytes = pristine_;
    bytes.replace(offset, 16, std::string(16, '\xa5'));
    WriteFile(path, bytes);
    std::string message;
    EXPECT_NO_THROW(message = OpenAndReadAll(path));
    if (!message.empty()) {
      EXPECT_EQ(ReadFile(path), bytes) << message;
    }
    fs::remove(path);
    fs::remove(path + "-wal");
    fs::remove(path + "-shm");
  }
}

// Found by fuzz/store_open_fuzzer: each escaped as an internal error.
TEST_F(StoreDamageTest, AnUnknownSchemaFormatInTheHeaderIsRefusedUnchanged) {
  std::string bytes = pristine_;
  bytes.replace(44, 4, "\xff\xff\xff\xff");  // the schema format number: "unsupported file format"
  ExpectRefusedUnchanged(bytes);
}

// Rewrites the pristine store with `sql` (as someone with the sqlite3 shell might) and
// returns its bytes.
std::string Edited(const TempDirForTest& dir, const std::string& pristine, const std::string& sql) {
  const std::string path = dir.File("edited.db");
  WriteFile(path, pristine);
  {
    sqlite::Database db = sqlite::Database::Open(path);
    db.Exec(sql);
  }
  std::string bytes = ReadFile(path);
  fs::remove(path);
  return bytes;
}

TEST_F(StoreDamageTest, AVersionOneLabelOnAVersionTwoStoreIsRefusedUnchanged) {
  ExpectRefusedUnchanged(
      Edited(dir_, pristine_, "UPDATE meta SET value = '1' WHERE key = 'schema_version'"));
}

TEST_F(StoreDamageTest, ATableWithoutItsColumnsIsRefusedUnchanged) {
  ExpectRefusedUnchanged(
      Edited(dir_, pristine_, "ALTER TABLE jobs RENAME COLUMN attempts TO tries"));
  ExpectRefusedUnchanged(Edited(dir_, pristine_, "DROP TABLE generation_members"));
}

TEST_F(StoreDamageTest, AMemberWhoseGraphIsGoneIsRefusedUnchanged) {
  ExpectRefusedUnchanged(Edited(dir_, pristine_,
                                "PRAGMA foreign_keys = OFF; DELETE FROM graphs WHERE id = "
                                "(SELECT MIN(graph_id) FROM generation_members)"));
}

TEST_F(StoreDamageTest, TextFileIsRefusedAsForeignUnchanged) {
  std::string toml;
  for (int i = 0; i < 50; ++i) toml += "[experiment]\npopulation = 8\n";
  ExpectRefusedUnchanged(toml, /*foreign=*/true);
  ExpectRefusedUnchanged("x", /*foreign=*/true);
}

TEST_F(StoreDamageTest, ForeignDatabaseIsRefusedUnchanged) {
  const std::string path = dir_.File("other.db");
  {
    sqlite::Database db = sqlite::Database::Open(path);
    db.Exec("CREATE TABLE people(name TEXT); INSERT INTO people VALUES ('ada')");
  }
  const std::string bytes = ReadFile(path);
  fs::remove(path);
  ExpectRefusedUnchanged(bytes, /*foreign=*/true);
}

}  // namespace
}  // namespace metapg
