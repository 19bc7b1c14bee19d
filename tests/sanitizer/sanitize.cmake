# HAIRVK_SANITIZE=ON: every target (the host, the CPU reference, the tests)
# with AddressSanitizer and UndefinedBehaviorSanitizer. UB aborts instead of
# printing and going on, so it fails the test that hit it.
option(HAIRVK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(NOT HAIRVK_SANITIZE)
  return()
endif()
# Without use-after-scope checks: GCC 12 spends 6-20x longer on every source
# that instantiates the shared shader math as C++ (fixed-size arrays in
# deeply inlined loops, each poisoned and unpoisoned per scope): trace.cpp
# took 297 s instead of 16 s, cpu_renderer.cpp 110 s instead of 18 s, most
# of the ASan build's time. Overflows of heap, stack and globals, use after
# free and undefined behaviour are still checked everywhere.
# -O1 -g1 (after the build type's -O2 -g, so they win): the instrumented
# shader math compiles about 40% faster (scene.cpp 39 s instead of 63 s), and
# line tables are all a sanitizer report needs; CI's 30 minutes are mostly
# this build and its suite.
add_compile_options(-fsanitize=address,undefined -fno-sanitize-address-use-after-scope -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1 -g1)
add_link_options(-fsanitize=address,undefined)

# Every target created from here on links sanitizer_runtime.cpp: the
# sanitizers' default options (leak suppressions from lsan.supp) and the
# Vulkan driver and layers kept mapped for LeakSanitizer. Options compiled in,
# not set in the tests' ENVIRONMENT: gtest_discover_tests keeps only the
# first entry of a list there.
add_library(hairvk_sanitizer_runtime OBJECT tests/sanitizer/sanitizer_runtime.cpp)
target_compile_definitions(hairvk_sanitizer_runtime PRIVATE
  HAIRVK_LSAN_SUPPRESSIONS="${PROJECT_SOURCE_DIR}/tests/sanitizer/lsan.supp")
link_libraries(hairvk_sanitizer_runtime ${CMAKE_DL_LIBS})
