# metapg_library(NAME SOURCES ... DEPS ...): one static library per module folder.
function(metapg_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
endfunction()

# metapg_test(NAME SOURCES ... DEPS ... [TORCH]): a GoogleTest binary registered with ctest.
# TORCH links LibTorch (the oracle); keep those tests in their own binary, its headers are heavy.
function(metapg_test name)
  if(NOT METAPG_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "TORCH" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  if(ARG_TORCH)
    target_link_libraries(${name} PRIVATE ${TORCH_LIBRARIES})
    target_precompile_headers(${name} PRIVATE <torch/torch.h>)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900)
endfunction()
