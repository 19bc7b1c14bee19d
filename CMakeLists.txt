cmake_minimum_required(VERSION 3.20)
project(hairvk VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(Threads REQUIRED)
# The command line's parser (host/cmd/cli.cpp), header-only: Debian libcli11-dev.
find_package(CLI11 2.1 REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
include(tests/sanitizer/sanitize.cmake)  # HAIRVK_SANITIZE

# Compute kernels: compiled to SPIR-V, validated with spirv-val and embedded
# in the binary, so it runs from any directory.
include(cmake/Shaders.cmake)
# host/ is layered (docs/conventions.md "Layout"); each layer lists its
# sources, and tests/test_layering checks that no include runs up a layer.
include(host/vk/sources.cmake)        # HAIRVK_VULKAN_SOURCES, HAIRVK_TEST_KERNELS
include(host/geometry/sources.cmake)  # HAIRVK_GEOMETRY_SOURCES, HAIRVK_GEOMETRY_KERNELS
include(host/shading/sources.cmake)   # HAIRVK_SHADING_SOURCES, HAIRVK_SHADING_KERNELS
include(host/io/sources.cmake)        # HAIRVK_IO_SOURCES, HAIRVK_IO_LIBRARIES
include(host/render/sources.cmake)    # HAIRVK_RENDER_SOURCES, HAIRVK_RENDER_KERNELS
include(host/cmd/sources.cmake)       # HAIRVK_COMMAND_SOURCES
hairvk_add_shaders(hairvk_shaders ${HAIRVK_SHADING_KERNELS} ${HAIRVK_GEOMETRY_KERNELS} ${HAIRVK_RENDER_KERNELS}
                   ${HAIRVK_TEST_KERNELS})

# The version and git commit (host/build_info.h), rewritten at every build so
# the commit is never stale.
set(HAIRVK_BUILD_INFO ${PROJECT_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(hairvk_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${HAIRVK_BUILD_INFO}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/BuildInfo.cmake
  BYPRODUCTS ${HAIRVK_BUILD_INFO}
  COMMENT "hairvk version and git commit")

# Its own library: the core and the command line (--version) both print it.
add_library(hairvk_build_version STATIC ${HAIRVK_BUILD_INFO})
target_include_directories(hairvk_build_version PUBLIC host)
add_dependencies(hairvk_build_version hairvk_build_info)

add_library(hairvk_core STATIC
  ${HAIRVK_VULKAN_SOURCES}
  ${HAIRVK_GEOMETRY_SOURCES}
  ${HAIRVK_SHADING_SOURCES}
  ${HAIRVK_IO_SOURCES}
  ${HAIRVK_RENDER_SOURCES}
)
target_include_directories(hairvk_core PUBLIC host shaders)
# The Vulkan loader is opened at run time (host/vk/loader.h), so hairvk starts
# without it; only the headers are needed to build.
target_compile_definitions(hairvk_core PUBLIC VK_NO_PROTOTYPES)
target_link_libraries(hairvk_core PUBLIC hairvk_build_version hairvk_shaders Vulkan::Headers glm::glm Threads::Threads
                      ${HAIRVK_IO_LIBRARIES} ${CMAKE_DL_LIBS})

# Embree 3: an optional benchmark dependency. With it `hairvk bench trace`
# measures Embree on the same curves and rays side by side, the yardstick the
# performance targets are stated in (docs/performance.md); nothing else uses it.
set(HAIRVK_BENCH_EMBREE AUTO CACHE STRING "Embree 3 comparison in hairvk bench trace: AUTO (when found), ON, OFF")
set_property(CACHE HAIRVK_BENCH_EMBREE PROPERTY STRINGS AUTO ON OFF)
if(HAIRVK_BENCH_EMBREE STREQUAL "ON")
  find_package(embree 3 REQUIRED)
elseif(HAIRVK_BENCH_EMBREE STREQUAL "AUTO")
  find_package(embree 3 QUIET)
elseif(NOT HAIRVK_BENCH_EMBREE STREQUAL "OFF")
  message(FATAL_ERROR "HAIRVK_BENCH_EMBREE is '${HAIRVK_BENCH_EMBREE}'; expected AUTO, ON or OFF")
endif()
if(embree_FOUND AND NOT HAIRVK_BENCH_EMBREE STREQUAL "OFF")
  set(HAIRVK_WITH_EMBREE ON)
  target_sources(hairvk_core PRIVATE host/geometry/embree_trace.cpp)
  target_link_libraries(hairvk_core PUBLIC embree)
  target_compile_definitions(hairvk_core PUBLIC HAIRVK_WITH_EMBREE)
  message(STATUS "hairvk: bench trace compares with Embree ${embree_VERSION}")
else()
  set(HAIRVK_WITH_EMBREE OFF)
  message(STATUS "hairvk: bench trace without Embree (Debian: libembree-dev; HAIRVK_BENCH_EMBREE=${HAIRVK_BENCH_EMBREE})")
endif()

include(host/preview/sources.cmake)  # hairvk_preview: the window (GLFW, Dear ImGui)

add_library(hairvk_cli STATIC ${HAIRVK_CLI_SOURCES})
target_include_directories(hairvk_cli PUBLIC host shaders)
target_link_libraries(hairvk_cli PUBLIC glm::glm hairvk_build_version PRIVATE CLI11::CLI11)

add_executable(hairvk ${HAIRVK_COMMAND_SOURCES})
target_link_libraries(hairvk PRIVATE hairvk_cli hairvk_core hairvk_preview)

enable_testing()
add_subdirectory(tests)
include(tests/fuzz.cmake)  # HAIRVK_FUZZ
