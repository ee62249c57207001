# NSGA-II on plain objective vectors (maximization); knows nothing of graphs.
# pagmo2 computes hypervolumes in three or more objectives, and is the tests' oracle.
find_package(pagmo REQUIRED)
metapg_library(metapg_moo
  SOURCES objectives.cc non_dominated_sort.cc crowding.cc tournament.cc survival.cc
          hypervolume.cc nsga2.cc
  DEPS metapg_core Pagmo::pagmo)
metapg_test(metapg_moo_test TIMEOUT 120
  SOURCES objectives_test.cc non_dominated_sort_test.cc crowding_test.cc tournament_test.cc
          survival_test.cc hypervolume_test.cc nsga2_test.cc
  DEPS metapg_moo)
