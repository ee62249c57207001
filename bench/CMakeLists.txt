# benchmarks: one Google Benchmark program per measured piece.

# engine: sgemm shapes and the critic MLP, ours against LibTorch (the only reason it links torch).
if(TORCH_LIBRARIES)
  add_executable(engine_bench engine_bench.cc)
  target_include_directories(engine_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(engine_bench PRIVATE metapg_nn benchmark::benchmark ${TORCH_LIBRARIES})
endif()

# environments: batched steps/s per environment, and the MuJoCo wrapper against bare mj_step.
add_executable(env_bench env_bench.cc)
target_link_libraries(env_bench PRIVATE metapg_env benchmark::benchmark)

# loss graph: one SAC forward-backward through the interpreter against the same in LibTorch.
if(TORCH_LIBRARIES)
  add_executable(loss_bench loss_bench.cc)
  target_include_directories(loss_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(loss_bench PRIVATE metapg_loss benchmark::benchmark ${TORCH_LIBRARIES})
endif()

# SAC update: the graph-driven Learner against the same update in LibTorch, 1 and 2 threads.
if(TORCH_LIBRARIES)
  add_executable(update_bench update_bench.cc)
  target_include_directories(update_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(update_bench PRIVATE metapg_rl benchmark::benchmark ${TORCH_LIBRARIES})
endif()

# NSGA-II: non-dominated sort, crowding, survival and hypervolume at MetaPG's population sizes.
add_executable(moo_bench moo_bench.cc)
target_link_libraries(moo_bench PRIVATE metapg_moo benchmark::benchmark)
