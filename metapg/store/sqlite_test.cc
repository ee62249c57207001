#include "metapg/store/sqlite.h"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "metapg/core/error.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg::sqlite {
namespace {

int64_t CountRows(Database& db) {
  Statement stmt = db.Prepare("SELECT COUNT(*) FROM t");
  EXPECT_TRUE(stmt.Step());
  return stmt.ColumnInt(0);
}

TEST(SqliteTest, BindsAndReadsEveryType) {
  TempDirForTest dir;
  Database db = Database::Open(dir.File("a.db"));
  db.Exec("CREATE TABLE t(i INTEGER, r REAL, s TEXT, n TEXT)");
  db.Prepare("INSERT INTO t VALUES (?, ?, ?, ?)")
      .Bind(1, int64_t{1} << 40)
      .Bind(2, 0.25)
      .Bind(3, std::string_view("a\0b", 3))
      .BindNull(4)
      .Run();
  Statement stmt = db.Prepare("SELECT i, r, s, n FROM t");
  ASSERT_TRUE(stmt.Step());
  EXPECT_EQ(stmt.ColumnInt(0), int64_t{1} << 40);
  EXPECT_EQ(stmt.ColumnDouble(1), 0.25);
  EXPECT_EQ(stmt.ColumnText(2), std::string("a\0b", 3));
  EXPECT_TRUE(stmt.IsNull(3));
  EXPECT_FALSE(stmt.Step());
}

TEST(SqliteTest, TransactionRollsBackUnlessCommitted) {
  TempDirForTest dir;
  Database db = Database::Open(dir.File("a.db"));
  db.Exec("CREATE TABLE t(x INTEGER)");
  {
    Transaction txn(db);
    db.Exec("INSERT INTO t VALUES (1)");
    txn.Commit();
  }
  try {
    Transaction txn(db);
    db.Exec("INSERT INTO t VALUES (2)");
    throw std::runtime_error("abandon");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(CountRows(db), 1);
}

TEST(SqliteTest, SqlErrorIsInternalErrorWithSqlAndMessage) {
  TempDirForTest dir;
  Database db = Database::Open(dir.File("a.db"));
  try {
    db.Exec("SELECT * FROM no_such_table");
    FAIL() << "expected an InternalError";
  } catch (const InternalError& e) {
    EXPECT_NE(std::string(e.what()).find("no such table: no_such_table"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("SELECT * FROM no_such_table"), std::string::npos)
        << e.what();
  }
}

TEST(SqliteTest, ALockHeldPastTheBusyTimeoutIsAStoreBusyErrorNotAnInternalOne) {
  TempDirForTest dir;
  const std::string path = dir.File("busy.db");
  Database holder = Database::Open(path);
  holder.Exec("PRAGMA journal_mode = WAL");
  holder.Exec("CREATE TABLE t(x)");
  holder.Exec("BEGIN IMMEDIATE");
  holder.Exec("INSERT INTO t VALUES (1)");
  Database writer = Database::Open(path);
  writer.SetBusyTimeout(50);
  try {
    writer.Exec("BEGIN IMMEDIATE");
    FAIL() << "a second write lock was granted";
  } catch (const StoreBusyError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("is busy"), std::string::npos) << message;
    EXPECT_NE(message.find("more than 50 ms"), std::string::npos) << message;
    EXPECT_NE(message.find("nothing was changed"), std::string::npos) << message;
  }
  // a reader of the same file is not held up by the lock (WAL)
  Database reader = Database::Open(path);
  Statement count = reader.Prepare("SELECT COUNT(*) FROM t");
  ASSERT_TRUE(count.Step());
  EXPECT_EQ(count.ColumnInt(0), 0);  // the holder's row is not committed
}

TEST(SqliteTest, UnopenablePathIsInputErrorNamingIt) {
  TempDirForTest dir;
  const std::string path = dir.File("missing_dir/a.db");
  try {
    Database::Open(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace metapg::sqlite
