# metapg report: the HTML report of a run. Graph drawings by Graphviz in-process (libgvc,
# Debian's libgraphviz-dev); the charts' JavaScript (Vega, Vega-Lite, vega-embed) is read at
# run time from web/node_modules, which scripts/install-deps fills with `npm ci`.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc)
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE METAPG_GIT_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT METAPG_GIT_VERSION)
  set(METAPG_GIT_VERSION "unknown")
endif()

metapg_library(metapg_report
  SOURCES run_environment.cc graph_svg.cc report_data.cc report_charts.cc html_report.cc
  DEPS metapg_search PkgConfig::GVC)
set_source_files_properties(run_environment.cc PROPERTIES
  COMPILE_DEFINITIONS "METAPG_GIT_VERSION=\"${METAPG_GIT_VERSION}\"")
set_source_files_properties(html_report.cc PROPERTIES
  COMPILE_DEFINITIONS "METAPG_REPORT_WEB_DIR_DEFAULT=\"${CMAKE_CURRENT_SOURCE_DIR}/web\"")
metapg_test(metapg_report_test SOURCES graph_svg_test.cc report_data_test.cc html_report_test.cc
  DEPS metapg_report)

if(METAPG_BUILD_TESTS)
  # a real browser: headless Chromium opens the report of a tiny run from disk
  add_test(NAME metapg_report_browser_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_report_browser_test PROPERTIES LABELS browser TIMEOUT 300)
endif()
