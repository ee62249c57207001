metapg_library(metapg_nn
  SOURCES mlp.cc categorical.cc tanh_gaussian.cc tanh_gaussian_vector.cc gaussian.cc
    observation_normalization.cc adam.cc polyak.cc agent.cc
  DEPS metapg_tensor mvec)
# sqrt without errno lets the fused Adam loop vectorize (v >= 0, so it never sets errno anyway);
# no FMA contraction keeps its AVX-512/AVX2/baseline clones bit-identical to each other.
set_source_files_properties(adam.cc polyak.cc PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-ffp-contract=off")
# the head's vector forms evaluate the scalar path's expressions operation by operation, so
# neither side may fuse a multiply and an add (only -march=native builds could on the scalar one).
set_source_files_properties(tanh_gaussian.cc tanh_gaussian_vector.cc PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off")
metapg_test(metapg_nn_test TIMEOUT 120
  SOURCES mlp_test.cc categorical_test.cc tanh_gaussian_test.cc tanh_gaussian_vector_test.cc
    gaussian_test.cc adam_test.cc polyak_test.cc agent_test.cc
  DEPS metapg_nn)
# every LibTorch-oracle test of metapg/nn lives in this one binary (its headers are heavy).
metapg_test(metapg_nn_torch_test TIMEOUT 120
  SOURCES mlp_torch_test.cc categorical_torch_test.cc tanh_gaussian_torch_test.cc gaussian_torch_test.cc
    adam_torch_test.cc
  DEPS metapg_nn TORCH)
