# Modules in dependency order (lower never includes higher). METAPG_MODULES can narrow the
# build to a prefix of them while working on one module.
set(METAPG_MODULES core graph moo tensor nn loss env rl fitness store config search CACHE STRING "metapg modules to build")
foreach(module ${METAPG_MODULES})
  add_subdirectory(${module})
endforeach()
# The report sits on top of search (it reads the store through it); outside the cached list
# above so that build folders configured before it existed pick it up.
if("search" IN_LIST METAPG_MODULES)
  add_subdirectory(report)
endif()
