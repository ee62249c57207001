# config module: the experiment file of `metapg evolve` (TOML), resolved, hashed and compared.
metapg_library(metapg_config
  SOURCES config_fields.cc experiment_config.cc toml_location.cc warmup_check.cc setting_axis.cc
          genome_config.cc
  DEPS metapg_fitness tomlplusplus::tomlplusplus)

metapg_test(metapg_config_test TIMEOUT 120
  SOURCES experiment_config_test.cc warmup_check_test.cc genome_config_test.cc
  DEPS metapg_config)
if(TARGET metapg_config_test)
  # the preset files and docs are read from the source tree.
  target_compile_definitions(metapg_config_test PRIVATE METAPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
