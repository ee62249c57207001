metapg_library(metapg_fitness SOURCES fitness.cc candidate.cc training_settings.cc result_json.cc
  training_eta.cc sample_efficiency.cc
  DEPS metapg_rl nlohmann_json::nlohmann_json)
metapg_test(metapg_fitness_test TIMEOUT 120 SOURCES fitness_test.cc candidate_test.cc training_settings_test.cc
  training_eta_test.cc sample_efficiency_test.cc
  DEPS metapg_fitness)
