# HAIRVK_FUZZ=ON: libFuzzer targets for every loader and for the command-line
# parser (tests/fuzz/), built with ASan and UBSan; tools/fuzz.sh configures
# build-fuzz/ with clang and runs them (docs/robustness.md). The targets link
# only the loaders or the parser, so the fuzz build skips the kernels and the
# renderers.
option(HAIRVK_FUZZ "Build the libFuzzer targets in tests/fuzz/ (needs clang)" OFF)
if(NOT HAIRVK_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HAIRVK_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++, "
                      "as tools/fuzz.sh does; this build's compiler is ${CMAKE_CXX_COMPILER_ID}")
endif()

set(HAIRVK_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_library(hairvk_fuzz_loaders STATIC
  ${HAIRVK_BUILD_INFO}
  host/io/hair_file.cpp
  host/io/pbrt_curves.cpp
  host/geometry/hair_model.cpp
  host/geometry/cubic_curves.cpp
  host/io/obj_file.cpp
  host/io/image_io.cpp
  host/io/hdr_file.cpp
  host/io/scene.cpp
  host/shading/hair_params.cpp
  host/io/output_file.cpp
  host/io/input_file.cpp
  host/render/film.cpp
  host/render/render_merge.cpp
)
target_include_directories(hairvk_fuzz_loaders PUBLIC host shaders)
target_compile_options(hairvk_fuzz_loaders PUBLIC -fsanitize=fuzzer-no-link ${HAIRVK_FUZZ_SANITIZERS})
target_link_options(hairvk_fuzz_loaders PUBLIC ${HAIRVK_FUZZ_SANITIZERS})
target_link_libraries(hairvk_fuzz_loaders PUBLIC glm::glm nlohmann_json::nlohmann_json OpenEXR::OpenEXR PNG::PNG)
add_dependencies(hairvk_fuzz_loaders hairvk_build_info)

foreach(target fuzz_hair_file fuzz_scene fuzz_obj_file fuzz_exr fuzz_hdr_file fuzz_pbrt_curves fuzz_merge)
  add_executable(${target} tests/fuzz/${target}.cpp)
  target_link_libraries(${target} PRIVATE hairvk_fuzz_loaders)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(fuzz_scene PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# The command-line parser, fed argument vectors; it runs no command, so it
# needs none of the loaders, only their include paths and sanitizer flags.
add_executable(fuzz_cli tests/fuzz/fuzz_cli.cpp ${HAIRVK_CLI_SOURCES})
target_link_libraries(fuzz_cli PRIVATE hairvk_fuzz_loaders CLI11::CLI11)
target_link_options(fuzz_cli PRIVATE -fsanitize=fuzzer)

# Seed corpora, one directory per target under corpus/: the project's own
# scenes and meshes (showcase/'s too), hand-made seeds from
# tests/fuzz/seeds/, and small .hair, EXR and HDR files written by
# make_fuzz_seeds.
add_executable(make_fuzz_seeds tests/fuzz/make_fuzz_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE hairvk_fuzz_loaders)
set(HAIRVK_FUZZ_CORPUS "${PROJECT_BINARY_DIR}/corpus")
file(GLOB HAIRVK_FUZZ_SCENE_SEEDS "${PROJECT_SOURCE_DIR}/scenes/*.json" "${PROJECT_SOURCE_DIR}/scenes/showcase/*.json")
file(GLOB HAIRVK_FUZZ_PBRT_SEEDS "${PROJECT_SOURCE_DIR}/tests/fuzz/seeds/pbrt/*.pbrt")
file(GLOB HAIRVK_FUZZ_OBJ_SEEDS "${PROJECT_SOURCE_DIR}/scenes/*.obj" "${PROJECT_SOURCE_DIR}/scenes/showcase/*.obj"
     "${PROJECT_SOURCE_DIR}/tests/fuzz/seeds/obj/*.obj")
file(GLOB HAIRVK_FUZZ_CLI_SEEDS "${PROJECT_SOURCE_DIR}/tests/fuzz/seeds/cli/*.args")
add_custom_target(fuzz_corpus
  COMMAND ${CMAKE_COMMAND} -E make_directory "${HAIRVK_FUZZ_CORPUS}/fuzz_scene" "${HAIRVK_FUZZ_CORPUS}/fuzz_obj_file"
  COMMAND ${CMAKE_COMMAND} -E copy ${HAIRVK_FUZZ_SCENE_SEEDS} "${HAIRVK_FUZZ_CORPUS}/fuzz_scene"
  COMMAND ${CMAKE_COMMAND} -E copy ${HAIRVK_FUZZ_OBJ_SEEDS} "${HAIRVK_FUZZ_CORPUS}/fuzz_obj_file"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${HAIRVK_FUZZ_CORPUS}/fuzz_pbrt_curves"
  COMMAND ${CMAKE_COMMAND} -E copy ${HAIRVK_FUZZ_PBRT_SEEDS} "${HAIRVK_FUZZ_CORPUS}/fuzz_pbrt_curves"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${HAIRVK_FUZZ_CORPUS}/fuzz_cli"
  COMMAND ${CMAKE_COMMAND} -E copy ${HAIRVK_FUZZ_CLI_SEEDS} "${HAIRVK_FUZZ_CORPUS}/fuzz_cli"
  COMMAND make_fuzz_seeds "${HAIRVK_FUZZ_CORPUS}/fuzz_hair_file" "${HAIRVK_FUZZ_CORPUS}/fuzz_exr"
          "${HAIRVK_FUZZ_CORPUS}/fuzz_hdr_file" "${HAIRVK_FUZZ_CORPUS}/fuzz_merge"
  COMMENT "Seeding the fuzz corpora in ${HAIRVK_FUZZ_CORPUS}")
