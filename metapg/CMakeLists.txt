# Modules in dependency order (lower never includes higher). METAPG_MODULES can narrow the
# build to a prefix of them while working on one module.
set(METAPG_MODULES core graph moo tensor nn loss env rl fitness store config search export CACHE STRING "metapg modules to build")
# a build dir configured before metapg/export existed keeps the old list in its cache
if("search" IN_LIST METAPG_MODULES AND NOT "export" IN_LIST METAPG_MODULES)
  list(APPEND METAPG_MODULES export)
endif()
foreach(module ${METAPG_MODULES})
  add_subdirectory(${module})
endforeach()
