metapg_library(metapg_store SOURCES sqlite.cc damaged_store.cc experiment_store.cc DEPS metapg_core SQLite::SQLite3)
metapg_test(metapg_store_test SOURCES sqlite_test.cc experiment_store_test.cc
  store_concurrency_test.cc store_crash_test.cc store_damage_test.cc DEPS metapg_store Threads::Threads)
