# In the main build: builds fuzz/ in a clang sub-build (build/fuzz-build, via METAPG_FUZZ) and
# registers each harness as a ctest test that fuzzes for METAPG_FUZZ_SECONDS on the seed
# corpus in fuzz/corpus/ (fuzz/run_fuzzer.sh). The product binary and the other tests stay
# on the main compiler.
# run_fuzzer.sh's own verdicts (no clang needed): zero or unknown executions fail
add_test(NAME fuzz_run_fuzzer_script COMMAND ${PROJECT_SOURCE_DIR}/fuzz/run_fuzzer_test.sh)
set_tests_properties(fuzz_run_fuzzer_script PROPERTIES TIMEOUT 15 LABELS fuzz)
find_program(METAPG_CLANGXX NAMES clang++-14 clang++)
find_program(METAPG_CLANG NAMES clang-14 clang)
if(NOT METAPG_CLANGXX OR NOT METAPG_CLANG)
  message(WARNING "clang not found: the fuzz tests are not built (scripts/install-deps installs "
                  "clang, libclang-rt-14-dev and libfuzzer-14-dev)")
  return()
endif()
set(METAPG_FUZZ_SECONDS 30 CACHE STRING "how long each fuzz test fuzzes, in seconds")
include(ExternalProject)
set(fuzz_build_dir ${CMAKE_BINARY_DIR}/fuzz-build)
set(fuzz_cache_args
    -DCMAKE_CXX_COMPILER:FILEPATH=${METAPG_CLANGXX}
    -DCMAKE_C_COMPILER:FILEPATH=${METAPG_CLANG}
    -DCMAKE_BUILD_TYPE:STRING=RelWithDebInfo
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO:STRING=-O1 -g"
    -DMETAPG_FUZZ:BOOL=ON
    -DMETAPG_BUILD_TESTS:BOOL=OFF
    -DMETAPG_BUILD_BENCH:BOOL=OFF
    # what the harnesses reach: no search, no moo (pagmo), no apps
    "-DMETAPG_ONLY_MODULES:STRING=core;graph;tensor;nn;loss;env;rl;fitness;store;config")
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND fuzz_cache_args -DCMAKE_CXX_COMPILER_LAUNCHER:STRING=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
set(fuzz_harnesses graph_file experiment_config setting store_open)
set(fuzz_binaries)
foreach(harness ${fuzz_harnesses})
  list(APPEND fuzz_binaries ${fuzz_build_dir}/fuzz/${harness}_fuzzer)
endforeach()
ExternalProject_Add(metapg_fuzzers
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${fuzz_build_dir}
  CMAKE_GENERATOR ${CMAKE_GENERATOR}
  CMAKE_CACHE_ARGS ${fuzz_cache_args}
  BUILD_COMMAND ${CMAKE_COMMAND} --build ${fuzz_build_dir} --target metapg_fuzzers
  BUILD_ALWAYS ON
  BUILD_BYPRODUCTS ${fuzz_binaries}
  INSTALL_COMMAND ""
  USES_TERMINAL_BUILD ON)
# each fuzzes for a fixed time: its limit is that time, plus the seeds' replay and startup
# (34 s in all for 30 s on 2 cores beside a CPU hog per core), with room for a slower machine
math(EXPR fuzz_timeout "${METAPG_FUZZ_SECONDS} * 2 + 120")
foreach(harness ${fuzz_harnesses})
  add_test(NAME fuzz_${harness}
           COMMAND ${PROJECT_SOURCE_DIR}/fuzz/run_fuzzer.sh ${fuzz_build_dir}/fuzz/${harness}_fuzzer
                   ${PROJECT_SOURCE_DIR}/fuzz/corpus/${harness} ${CMAKE_BINARY_DIR}/fuzz-corpus/${harness}
                   ${METAPG_FUZZ_SECONDS})
  set_tests_properties(fuzz_${harness} PROPERTIES TIMEOUT ${fuzz_timeout} LABELS fuzz)
endforeach()
