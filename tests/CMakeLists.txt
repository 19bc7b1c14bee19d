find_package(GTest REQUIRED)

# The Python tests need numpy and jsonschema (tools/install-deps.sh installs
# Debian's python3-numpy and python3-jsonschema). A python3 first on PATH
# without them (pyenv's, a virtualenv's) would fail those tests, so unless
# Python3_EXECUTABLE is given, take the first of PATH's python3 and Debian's
# /usr/bin/python3 that imports both.
if(NOT Python3_EXECUTABLE)
  find_program(HAIRVK_PATH_PYTHON NAMES python3)
  foreach(candidate IN ITEMS "${HAIRVK_PATH_PYTHON}" /usr/bin/python3)
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy, jsonschema" RESULT_VARIABLE missing_modules
                      OUTPUT_QUIET ERROR_QUIET)
      if(missing_modules EQUAL 0)
        set(Python3_EXECUTABLE "${candidate}")
        break()
      endif()
    endif()
  endforeach()
  if(NOT Python3_EXECUTABLE)
    message(WARNING "No python3 on PATH or at /usr/bin/python3 imports numpy and jsonschema: the Python tests "
                    "will fail (tools/install-deps.sh installs python3-numpy and python3-jsonschema, or pass "
                    "-DPython3_EXECUTABLE=...)")
  endif()
endif()
include(GoogleTest)

# Every test runs with the Khronos validation layer on (HAIRVK_VALIDATION=1):
# host/vk/context.cpp turns any validation message into a failure.
set(HAIRVK_TEST_ENV "HAIRVK_VALIDATION=1")

# hairvk_add_gtest(NAME SOURCES...): one gtest executable, each TEST a ctest test.
function(hairvk_add_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hairvk_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    HAIRVK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HAIRVK_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    HAIRVK_BINARY="$<TARGET_FILE:hairvk>")
  add_dependencies(${name} hairvk)
  gtest_discover_tests(${name} PROPERTIES ENVIRONMENT "${HAIRVK_TEST_ENV}" DISCOVERY_TIMEOUT 60)
endfunction()

include(robustness.cmake)  # bad-input and loader regression tests (docs/robustness.md)

include(bsdf.cmake)
include(vulkan_core.cmake)
include(geometry.cmake)
include(render.cmake)
include(outputs.cmake)   # EXR attributes, PNG, convert and info (docs/outputs.md)
include(preview.cmake)
include(stability.cmake)  # GPU float against CPU double at the extremes (docs/stability.md)
include(tools.cmake)      # the Python tools: Blender/Cycles, USD (skipped without blender / usd-core)
include(cli.cmake)        # the command line: parser, commands' options, README's list against --help

# No include runs up a layer of host/ or shaders/ (docs/conventions.md "Layout").
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layering.NoIncludeRunsUpALayer COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME Layering.CheckerFindsPlantedViolations COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_layers.py --self-test)
