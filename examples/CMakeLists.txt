# Examples of a task of your own (docs/ENVIRONMENTS.md, "Your own task"). The plugins are
# built into build/examples/ with the names their configs use.

function(metapg_env_plugin name)
  add_library(${name} MODULE ${ARGN})
  # a plugin needs only the ABI header, never metapg's libraries.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples
    CXX_VISIBILITY_PRESET hidden)
endfunction()

metapg_env_plugin(pendulum_plugin pendulum_plugin/pendulum_plugin.cc)
# dm_control's reacher on MuJoCo: the plugin links MuJoCo itself.
metapg_env_plugin(reacher_plugin reacher_plugin/reacher_plugin.cc)
target_link_libraries(reacher_plugin PRIVATE mujoco::mujoco)

if(METAPG_BUILD_TESTS)
  add_test(NAME metapg_env_sources_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/env_sources_test.sh $<TARGET_FILE:metapg>
                   $<TARGET_FILE:pendulum_plugin>)
  set_tests_properties(metapg_env_sources_test PROPERTIES TIMEOUT 300)  # ~30 s measured under load 8
endif()
