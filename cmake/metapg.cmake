# metapg_library(NAME SOURCES ... DEPS ...): one static library per module folder.
function(metapg_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
endfunction()

# metapg_test(NAME SOURCES ... DEPS ... [TORCH] [TIMEOUT SECONDS]): a GoogleTest binary
# registered with ctest. TORCH links LibTorch (the oracle); keep those tests in their own
# binary, its headers are heavy. TIMEOUT is ctest's limit for each of its tests: about 5x the
# slowest one's measured time on the slowest machine class it ran on (docs/TESTING.md), and
# METAPG_DEFAULT_TEST_TIMEOUT for a binary until it is measured. No test may hang CI.
set(METAPG_DEFAULT_TEST_TIMEOUT 120)
function(metapg_test name)
  if(NOT METAPG_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "TORCH" "TIMEOUT" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT ${METAPG_DEFAULT_TEST_TIMEOUT})
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  if(ARG_TORCH)
    target_link_libraries(${name} PRIVATE ${TORCH_LIBRARIES})
    target_precompile_headers(${name} PRIVATE <torch/torch.h>)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
endfunction()
