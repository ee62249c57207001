# Modules in dependency order (lower never includes higher).
set(metapg_modules core graph moo tensor nn loss env rl fitness store config search export report)
# METAPG_ONLY_MODULES narrows the build to some of them (the fuzz sub-build does); empty means
# all. It names a subset rather than holding the list, so that a build folder configured
# before a module existed still builds the new module.
set(METAPG_ONLY_MODULES "" CACHE STRING "build only these metapg modules (empty: all)")
foreach(module ${metapg_modules})
  if(NOT METAPG_ONLY_MODULES OR module IN_LIST METAPG_ONLY_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()
