# env module: batched environments (Pendulum, RWRL Cartpole and Walker on MuJoCo, Gymnasium's
# discrete CartPole-v1, Acrobot-v1 and MountainCar-v0),
# perturbation families and the registry.

# Debian's libmujoco-dev 2.2.2 exports an include path of qhull's that the package does not
# install (/usr/include/libqhull_r), which CMake rejects; drop paths that do not exist.
get_target_property(metapg_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
if(metapg_mujoco_includes)
  set(metapg_mujoco_existing "")
  foreach(dir IN LISTS metapg_mujoco_includes)
    if(EXISTS "${dir}")
      list(APPEND metapg_mujoco_existing "${dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${metapg_mujoco_existing}")
endif()

# The MJCF models are compiled in, so nothing has to be found on disk at run time.
set(METAPG_ENV_ASSETS
  ${PROJECT_SOURCE_DIR}/assets/mujoco/cartpole.xml
  ${PROJECT_SOURCE_DIR}/assets/mujoco/walker.xml)
list(JOIN METAPG_ENV_ASSETS "|" metapg_env_asset_arg)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cc
          -DFILES=${metapg_env_asset_arg} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${METAPG_ENV_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding assets/mujoco"
  VERBATIM)

metapg_library(metapg_env
  SOURCES
    acrobot_v1.cc
    assets.cc
    batched_env.cc
    cartpole.cc
    cartpole_v1.cc
    env_source.cc
    env_source_name.cc
    env_spec.cc
    external_env.cc
    joint_randomizer.cc
    mjcf_edit.cc
    mujoco_env.cc
    mujoco_errors.cc
    mountaincar_v0.cc
    mujoco_model.cc
    pendulum.cc
    perturbation.cc
    perturbation_toml.cc
    registry.cc
    tolerance.cc
    walker.cc
    ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cc
  DEPS metapg_core mujoco::mujoco tomlplusplus::tomlplusplus)
# plugins (dlopen) and Python environments (an embedded CPython); not in the fuzz sub-build,
# where a fuzzed config must not load or import code (env_source.cc refuses the names there).
if(METAPG_FUZZ)
  target_compile_definitions(metapg_env PRIVATE METAPG_ENV_NO_SOURCES)
else()
  target_sources(metapg_env PRIVATE plugin_env.cc python_env.cc python_values.cc)
  target_link_libraries(metapg_env PUBLIC pybind11::embed ${CMAKE_DL_LIBS})
endif()

metapg_test(metapg_env_test TIMEOUT 120
  SOURCES
    acrobot_v1_test.cc
    batched_env_test.cc
    cartpole_test.cc
    cartpole_v1_test.cc
    conformance_test.cc
    env_spec_test.cc
    mjcf_edit_test.cc
    mountaincar_v0_test.cc
    mujoco_env_test.cc
    mujoco_errors_test.cc
    pendulum_test.cc
    perturbation_test.cc
    tolerance_test.cc
    walker_test.cc
  DEPS metapg_env)

# Plugins that fail on purpose (testdata/faulty_plugin.cc), for plugin_env_test's error paths.
if(METAPG_BUILD_TESTS)
  foreach(variant faulty abi_mismatch no_env_symbol)
    add_library(metapg_test_plugin_${variant} MODULE testdata/faulty_plugin.cc)
    target_include_directories(metapg_test_plugin_${variant} PRIVATE ${PROJECT_SOURCE_DIR})
  endforeach()
  target_compile_definitions(metapg_test_plugin_abi_mismatch PRIVATE FAULTY_ABI_VERSION=999)
  target_compile_definitions(metapg_test_plugin_no_env_symbol PRIVATE FAULTY_NO_ENV_SYMBOL)
endif()

metapg_test(metapg_env_source_test TIMEOUT 120
  SOURCES
    env_source_name_test.cc
    plugin_env_test.cc
    python_env_test.cc
  DEPS metapg_env)
if(METAPG_BUILD_TESTS)
  add_dependencies(metapg_env_test pendulum_plugin reacher_plugin)
  target_compile_definitions(metapg_env_test PRIVATE
    METAPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    METAPG_PENDULUM_PLUGIN="$<TARGET_FILE:pendulum_plugin>"
    METAPG_REACHER_PLUGIN="$<TARGET_FILE:reacher_plugin>")
  add_dependencies(metapg_env_source_test pendulum_plugin reacher_plugin metapg_test_plugin_faulty
                   metapg_test_plugin_abi_mismatch metapg_test_plugin_no_env_symbol)
  target_compile_definitions(metapg_env_source_test PRIVATE
    METAPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    METAPG_PENDULUM_PLUGIN="$<TARGET_FILE:pendulum_plugin>"
    METAPG_REACHER_PLUGIN="$<TARGET_FILE:reacher_plugin>"
    METAPG_FAULTY_PLUGIN="$<TARGET_FILE:metapg_test_plugin_faulty>"
    METAPG_ABI_MISMATCH_PLUGIN="$<TARGET_FILE:metapg_test_plugin_abi_mismatch>"
    METAPG_NO_ENV_SYMBOL_PLUGIN="$<TARGET_FILE:metapg_test_plugin_no_env_symbol>")
endif()
