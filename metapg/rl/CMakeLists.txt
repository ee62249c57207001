# metapg_env joins the deps when the training loop lands (replay, rollouts).
metapg_library(metapg_rl SOURCES learner.cc DEPS metapg_loss)
metapg_test(metapg_rl_test SOURCES learner_test.cc DEPS metapg_rl)
# every LibTorch-oracle test of metapg/rl lives in this one binary (its headers are heavy).
metapg_test(metapg_rl_torch_test SOURCES learner_torch_test.cc DEPS metapg_rl TORCH)
