metapg_library(metapg_loss
  SOURCES op_kernels.cc loss_program.cc functional_hash.cc
  DEPS metapg_graph metapg_nn)
metapg_test(metapg_loss_test SOURCES functional_hash_test.cc loss_program_test.cc DEPS metapg_loss)
