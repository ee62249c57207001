metapg_library(metapg_fitness SOURCES fitness.cc DEPS metapg_env)
metapg_test(metapg_fitness_test SOURCES fitness_test.cc DEPS metapg_fitness)
