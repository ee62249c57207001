metapg_library(metapg_nn SOURCES mlp.cc tanh_gaussian.cc DEPS metapg_tensor)
metapg_test(metapg_nn_test SOURCES mlp_test.cc tanh_gaussian_test.cc DEPS metapg_nn)
# every LibTorch-oracle test of metapg/nn lives in this one binary (its headers are heavy).
metapg_test(metapg_nn_torch_test SOURCES mlp_torch_test.cc tanh_gaussian_torch_test.cc
            DEPS metapg_nn TORCH)
