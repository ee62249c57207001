# env module: batched environments (Pendulum, RWRL Cartpole and Walker on MuJoCo),
# perturbation families and the registry.
metapg_library(metapg_env
  SOURCES
    batched_env.cc
    env_spec.cc
    pendulum.cc
    perturbation.cc
    perturbation_toml.cc
    registry.cc
  DEPS metapg_core tomlplusplus::tomlplusplus)

metapg_test(metapg_env_test
  SOURCES
    conformance_test.cc
    env_spec_test.cc
    pendulum_test.cc
    perturbation_test.cc
  DEPS metapg_env)
