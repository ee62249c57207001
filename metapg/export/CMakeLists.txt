metapg_library(metapg_export SOURCES pytorch_export.cc DEPS metapg_graph)
# The export test runs the exported code under Debian's python3 and python3-torch
# (scripts/install-deps): /usr/bin's, not whichever python3 comes first on PATH.
if(METAPG_BUILD_TESTS)
  find_program(METAPG_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
endif()
metapg_test(metapg_export_test TIMEOUT 120 SOURCES pytorch_export_test.cc
  DEPS metapg_export metapg_loss metapg_search)
if(METAPG_BUILD_TESTS)
  target_compile_definitions(metapg_export_test PRIVATE
    METAPG_PYTHON3="${METAPG_DEBIAN_PYTHON3}"
    METAPG_EXPORT_CHECK_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/pytorch_export_check.py"
    METAPG_EXPORT_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/testdata")
endif()
