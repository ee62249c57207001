# benchmarks: one Google Benchmark program per measured piece.

# metapg_bench(NAME DEPS ... [TORCH]): TORCH links LibTorch for an in-process baseline; such a
# benchmark is skipped when the tests (and so LibTorch) are not configured.
function(metapg_bench name)
  cmake_parse_arguments(ARG "TORCH" "" "DEPS" ${ARGN})
  if(ARG_TORCH AND NOT TORCH_LIBRARIES)
    return()
  endif()
  add_executable(${name} ${name}.cc)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  if(ARG_TORCH)
    target_link_libraries(${name} PRIVATE ${TORCH_LIBRARIES})
  endif()
endfunction()

# engine: sgemm shapes and the critic MLP, ours against LibTorch.
metapg_bench(engine_bench DEPS metapg_nn TORCH)
# environments: batched steps/s per environment, and the MuJoCo wrapper against bare mj_step.
metapg_bench(env_bench DEPS metapg_env)
# loss graph: one SAC forward-backward through the interpreter against the same in LibTorch.
metapg_bench(loss_bench DEPS metapg_loss TORCH)
# SAC update: the graph-driven Learner against the same update in LibTorch, 1 and 2 threads.
metapg_bench(update_bench DEPS metapg_rl TORCH)
# rollout trainer: PPO's env steps/s at CleanRL's sizes, split into environment, acting, updates.
metapg_bench(rollout_bench DEPS metapg_rl)
# NSGA-II: non-dominated sort, crowding, survival and hypervolume at MetaPG's population sizes.
metapg_bench(moo_bench DEPS metapg_moo)
# the PostgreSQL store under 64 worker processes: claims/s, peak connections, jobs table size.
metapg_bench(store_load_bench DEPS metapg_store)
target_compile_definitions(store_load_bench PRIVATE METAPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# the optimizer step against the same traffic without the divider: what Adam's square root
# and division cost on this CPU.
metapg_bench(adam_bench DEPS metapg_nn)
# what readers (show, report) cost a writer committing back to back: commits/s with 0, 1 and 2
# reader processes beside it (docs/STORE.md).
metapg_bench(store_readers_bench DEPS metapg_store)
