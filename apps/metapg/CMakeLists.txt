add_executable(metapg main.cc env_command.cc graph_command.cc train_command.cc blend_command.cc
  evolve_command.cc report_command.cc store_command.cc tune_command.cc transfer_command.cc
  halving_command.cc)
target_include_directories(metapg PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(metapg PRIVATE metapg_core metapg_graph metapg_loss metapg_env metapg_fitness metapg_search metapg_export
  metapg_report CLI11::CLI11)

# timeouts: about 5x each test's time on 2 cores beside a CPU hog per core (docs/TESTING.md)
if(METAPG_BUILD_TESTS)
  add_test(NAME metapg_cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:metapg>)
  add_test(NAME metapg_export_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/export_test.sh $<TARGET_FILE:metapg>)
  add_test(NAME metapg_precision_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/precision_test.sh $<TARGET_FILE:metapg>)
  add_test(NAME metapg_blend_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/blend_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_cli_test metapg_export_test metapg_precision_test metapg_blend_test
                       PROPERTIES TIMEOUT 120)
endif()
if(METAPG_BUILD_TESTS)
  add_test(NAME metapg_evolve_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/evolve_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_evolve_test PROPERTIES TIMEOUT 480)
  add_test(NAME metapg_interrupt_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_interrupt_test PROPERTIES TIMEOUT 360)
  add_test(NAME metapg_damaged_store_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/damaged_store_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_damaged_store_test PROPERTIES TIMEOUT 300)
endif()
if(METAPG_BUILD_TESTS)
  # a PostgreSQL store with workers of their own, against a server the test starts
  add_test(NAME metapg_cluster_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_cluster_test PROPERTIES LABELS postgres TIMEOUT 300)
  # a real single-node Slurm runs scripts/slurm/metapg-workers.sbatch; exit 77 (skipped, with
  # the reason) where slurmctld or slurmd cannot start
  add_test(NAME metapg_slurm_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_slurm_test PROPERTIES LABELS "postgres;slurm" TIMEOUT 300
                       SKIP_RETURN_CODE 77)
  add_test(NAME metapg_evolve_set_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/evolve_set_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_evolve_set_test PROPERTIES TIMEOUT 120)
  add_test(NAME metapg_evolve_on_policy_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/evolve_on_policy_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_evolve_on_policy_test PROPERTIES TIMEOUT 120)
  add_test(NAME metapg_genome_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/genome_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_genome_test PROPERTIES TIMEOUT 300)
  add_test(NAME metapg_evolve_sample_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/evolve_sample_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_evolve_sample_test PROPERTIES TIMEOUT 180)
  add_test(NAME metapg_tune_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tune_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_tune_test PROPERTIES TIMEOUT 900)
endif()
if(METAPG_BUILD_TESTS)
  # issue 26: the same results with 1 and 2 workers on Cartpole (evolve, tune, transfer), and
  # failed evaluations marked failed with exit 4 (205 s on 2 cores beside a CPU hog per core)
  add_test(NAME metapg_worker_count_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/worker_count_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_worker_count_test PROPERTIES TIMEOUT 1000)
endif()
