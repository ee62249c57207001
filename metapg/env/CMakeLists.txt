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
    env_spec.cc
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
