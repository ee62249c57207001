metapg_library(metapg_search
  SOURCES mutation.cc evaluate_job.cc job_runner.cc evolution.cc worker_pool.cc worker.cc
          results_output.cc stored_data.cc evolution_eta.cc interrupt.cc engine_fingerprint.cc
          tune_space.cc tune_trial.cc tune_ranking.cc tune.cc tune_output.cc tune_session.cc
          tune_eta.cc evaluation_cost.cc
          comparison_table.cc algorithm_source.cc run_tables.cc memory_watchdog.cc
          failed_evaluations.cc genome.cc genome_mutation.cc objective_set.cc
  DEPS metapg_graph metapg_moo metapg_loss metapg_fitness metapg_store metapg_config)
metapg_test(metapg_search_test TIMEOUT 120 SOURCES mutation_test.cc evolution_test.cc results_output_test.cc
  evolution_eta_test.cc random_graph_check_test.cc memory_watchdog_test.cc evaluate_job_test.cc
  genome_test.cc genome_evolution_test.cc objective_set_test.cc evolution_sample_test.cc
  stored_data_test.cc
  DEPS metapg_search)
metapg_test(metapg_tune_test TIMEOUT 120 SOURCES tune_space_test.cc tune_ranking_test.cc tune_test.cc tune_eta_test.cc
  comparison_table_test.cc run_tables_test.cc algorithm_source_test.cc
  DEPS metapg_search)
if(TARGET metapg_tune_test)
  # the reproduction's config and space files are read from the source tree
  target_compile_definitions(metapg_tune_test PRIVATE METAPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# store copy of a run with [genome] settings, SQLite -> PostgreSQL -> SQLite, against a server
# the binary starts (scripts/pg-test-server), labelled `postgres` as the store's own tests
if(METAPG_BUILD_TESTS)
  add_executable(metapg_genome_store_test genome_store_test.cc)
  target_link_libraries(metapg_genome_store_test PRIVATE metapg_search GTest::gtest
    GTest::gtest_main)
  target_compile_definitions(metapg_genome_store_test PRIVATE
    METAPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME metapg_genome_store_test COMMAND metapg_genome_store_test)
  set_tests_properties(metapg_genome_store_test PROPERTIES LABELS postgres TIMEOUT 300)
endif()
