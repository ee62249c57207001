metapg_library(metapg_rl
  SOURCES learner.cc replay_buffer.cc evaluation.cc trainer.cc task_inputs.cc epsilon_greedy.cc
    gae.cc rollout_trainer.cc running_mean_std.cc normalizers.cc
  DEPS metapg_loss metapg_env)
metapg_test(metapg_rl_test TIMEOUT 240 SOURCES evaluation_test.cc learner_test.cc replay_buffer_test.cc trainer_test.cc
  gae_test.cc rollout_trainer_test.cc running_mean_std_test.cc normalizers_test.cc
  learner_vector_head_test.cc
  DEPS metapg_rl)
# every LibTorch-oracle test of metapg/rl lives in this one binary (its headers are heavy).
metapg_test(metapg_rl_torch_test TIMEOUT 180 SOURCES learner_torch_test.cc DEPS metapg_rl TORCH)
