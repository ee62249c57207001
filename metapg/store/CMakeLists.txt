metapg_library(metapg_store SOURCES sqlite.cc damaged_store.cc experiment_store.cc
  sqlite_experiment_store.cc sqlite_store_rows.cc postgres.cc postgres_experiment_store.cc
  postgres_store_rows.cc store_copy.cc
  DEPS metapg_core SQLite::SQLite3 PostgreSQL::PostgreSQL)
metapg_test(metapg_store_test TIMEOUT 320 SOURCES sqlite_test.cc experiment_store_test.cc
  sqlite_experiment_store_test.cc store_concurrency_test.cc store_crash_test.cc
  store_damage_test.cc store_copy_test.cc store_readers_test.cc DEPS metapg_store Threads::Threads)

# The shared store suites and the backend's own tests against a real PostgreSQL server that
# the binary starts (scripts/pg-test-server): one ctest test, so one server, labelled
# `postgres` (ctest -L postgres runs them alone).
if(METAPG_BUILD_TESTS)
  target_compile_definitions(metapg_store_test PRIVATE METAPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_executable(metapg_store_postgres_test experiment_store_test.cc store_concurrency_test.cc
    store_copy_test.cc store_readers_test.cc postgres_experiment_store_test.cc)
  target_link_libraries(metapg_store_postgres_test PRIVATE metapg_store Threads::Threads
    GTest::gtest GTest::gtest_main)
  target_compile_definitions(metapg_store_postgres_test PRIVATE
    METAPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME metapg_store_postgres_test COMMAND metapg_store_postgres_test)
  set_tests_properties(metapg_store_postgres_test PROPERTIES LABELS postgres TIMEOUT 600)
endif()
