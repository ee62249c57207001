# The fuzz sub-build (METAPG_FUZZ=ON): clang, with AddressSanitizer and
# UndefinedBehaviorSanitizer everywhere and libFuzzer's coverage instrumentation on the
# libraries; the harnesses in fuzz/ link libFuzzer's main. Nothing else is built.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "METAPG_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()
add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g)
add_link_options(-fsanitize=address,undefined)
