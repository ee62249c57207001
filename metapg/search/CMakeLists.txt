metapg_library(metapg_search SOURCES mutation.cc DEPS metapg_graph)
    metapg_test(metapg_search_test SOURCES mutation_test.cc DEPS metapg_search)
