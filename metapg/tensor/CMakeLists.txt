metapg_library(metapg_tensor SOURCES matrix.cc gemm.cc precision.cc bf16.cc product_engine.cc thin_product.cc cpu_isa.cc DEPS metapg_core DNNL::dnnl OpenMP::OpenMP_CXX)
metapg_test(metapg_tensor_test TIMEOUT 120 SOURCES matrix_test.cc gemm_test.cc bf16_test.cc product_engine_test.cc precision_test.cc
  cpu_isa_test.cc thin_product_test.cc DEPS metapg_tensor)
