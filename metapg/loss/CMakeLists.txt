metapg_library(metapg_loss
  SOURCES op_kernels.cc discrete_kernels.cc gaussian_kernels.cc loss_program.cc functional_hash.cc
  DEPS metapg_graph metapg_nn)
metapg_test(metapg_loss_test TIMEOUT 120 SOURCES functional_hash_test.cc loss_program_test.cc
  trajectory_scan_test.cc DEPS metapg_loss)
# every LibTorch-oracle test of metapg/loss lives in this one binary (its headers are heavy).
metapg_test(metapg_loss_torch_test TIMEOUT 120 SOURCES op_conformance_test.cc sac_oracle_test.cc
  discrete_oracle_test.cc on_policy_oracle_test.cc
  DEPS metapg_loss TORCH)
if(TARGET metapg_loss_torch_test)
  # on_policy_oracle_test reads configs/graphs/dpo.json from the source tree.
  target_compile_definitions(metapg_loss_torch_test PRIVATE METAPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
