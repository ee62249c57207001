cmake_minimum_required(VERSION 3.25)
project(metapg LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -march=native is off by default so that results are reproducible across machines of one
# architecture; oneDNN dispatches its own kernels at run time either way.
option(METAPG_NATIVE "Compile with -march=native" OFF)
option(METAPG_BUILD_TESTS "Build the tests (they need LibTorch as an oracle)" ON)
option(METAPG_BUILD_BENCH "Build the benchmarks" ON)
# fuzz/: METAPG_FUZZ_TESTS builds the libFuzzer harnesses in a clang sub-build and runs each
# for a bounded time in ctest; METAPG_FUZZ=ON is that sub-build (cmake/fuzz_tests.cmake).
option(METAPG_FUZZ_TESTS "Fuzz the input parsers in ctest (a clang sub-build)" ON)
option(METAPG_FUZZ "Build only the libFuzzer harnesses, with clang, ASan and UBSan" OFF)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# GCC 12 warns -Wrestrict inside libstdc++'s own std::string code once it is inlined at -O2
# (a known false positive, GCC bug 105329: "literal" + std::to_string(n), even a plain
# assignment of a short literal); each one points into basic_string.h, not at our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(METAPG_FUZZ)
  include(cmake/fuzz_flags.cmake)
endif()
if(METAPG_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)
find_package(dnnl REQUIRED)
find_package(mujoco REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PostgreSQL REQUIRED)  # libpq: the PostgreSQL experiment store
find_package(tomlplusplus REQUIRED)
# Python environments (metapg/env/python_env.cc) run in an embedded CPython: Debian's
# python3-dev and pybind11-dev. Debian's interpreter, not one earlier on PATH (pyenv), so the
# library linked is the one the package installed.
# The fuzz sub-build has neither source: a fuzzed config must not import or load code.
if(NOT METAPG_FUZZ)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Embed)
  find_package(pybind11 CONFIG REQUIRED)
endif()

if(METAPG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # LibTorch is the tests' oracle only: nothing outside *_test targets links it.
  find_package(Torch REQUIRED)
endif()
if(METAPG_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

include(cmake/metapg.cmake)

add_subdirectory(metapg)
if(METAPG_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()
add_subdirectory(apps/metapg)
add_subdirectory(examples)
if(METAPG_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(METAPG_BUILD_TESTS AND METAPG_FUZZ_TESTS)
  include(cmake/fuzz_tests.cmake)
endif()
if(METAPG_BUILD_TESTS)
  # no test may hang CI: this one fails, naming them, if any test has no TIMEOUT
  add_test(NAME metapg_every_test_has_a_timeout
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-test-timeouts ${CMAKE_BINARY_DIR})
  set_tests_properties(metapg_every_test_has_a_timeout PROPERTIES TIMEOUT 60)
endif()
