metapg_library(metapg_core SOURCES rng.cc cores.cc DEPS)
metapg_test(metapg_core_test TIMEOUT 120 SOURCES rng_test.cc cores_test.cc child_process_for_test_test.cc DEPS
            metapg_core)
