# metapg report: the HTML report of a run. Graph drawings by Graphviz in-process (libgvc,
# Debian's libgraphviz-dev); the charts' JavaScript (Vega, Vega-Lite, vega-embed) is read at
# run time from web/node_modules, which scripts/install-deps fills with `npm ci`.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc)
# the version `metapg report` and `metapg evolve` record, refreshed at every build
set(version_header ${CMAKE_CURRENT_BINARY_DIR}/generated/metapg/report/git_version.h)
add_custom_target(metapg_git_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${version_header}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_version.cmake
  BYPRODUCTS ${version_header}
  COMMENT "metapg version (git describe)")

metapg_library(metapg_report
  SOURCES run_environment.cc graph_svg.cc report_data.cc report_charts.cc html_text.cc
          algorithm_card.cc html_report.cc chart_style.cc search_charts.cc blend_curve.cc
          blend_charts.cc objective_charts.cc
  DEPS metapg_search metapg_export PkgConfig::GVC)
add_dependencies(metapg_report metapg_git_version)
target_include_directories(metapg_report PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_source_files_properties(html_report.cc PROPERTIES
  COMPILE_DEFINITIONS "METAPG_REPORT_WEB_DIR_DEFAULT=\"${CMAKE_CURRENT_SOURCE_DIR}/web\"")
metapg_test(metapg_report_test TIMEOUT 120 SOURCES graph_svg_test.cc report_data_test.cc html_report_test.cc
  blend_curve_test.cc objective_charts_test.cc
  DEPS metapg_report)

if(METAPG_BUILD_TESTS)
  # a real browser: headless Chromium opens the report of a tiny run from disk
  add_test(NAME metapg_report_browser_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_test.sh $<TARGET_FILE:metapg>)
  set_tests_properties(metapg_report_browser_test PROPERTIES LABELS browser TIMEOUT 180)
endif()
