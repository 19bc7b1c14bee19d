# The renderer: scene files, the shared path tracer's C++ build, the CPU
# reference renderer, the GPU wavefront renderer and its kernels, image
# files, the render/merge commands and bench render.
# nlohmann-json parses scenes; OpenEXR writes and reads EXR; zlib deflates PNG.
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(ZLIB REQUIRED)
set(HAIRVK_RENDER_SOURCES
  host/render/scene.cpp
  host/render/obj_file.cpp
  host/render/render_scene.cpp
  host/render/image_io.cpp
  host/render/cpu_renderer.cpp
  host/render/gpu_renderer.cpp
  host/render/cmd_render.cpp
  host/render/cmd_merge.cpp
  host/render/scene_hash.cpp
  host/render/bench_render.cpp
  host/render/render_measure.cpp
  host/render/cmd_tradeoff.cpp
)
set(HAIRVK_RENDER_KERNELS
  shaders/render_generate.comp
  shaders/render_extend.comp
  shaders/render_shade.comp
  shaders/render_connect.comp
  shaders/render_accumulate.comp
)
# Each also built to read the model arrays by address (shaders/model_arrays.glsl).
set(HAIRVK_RENDER_KERNELS_BY_ADDRESS ${HAIRVK_RENDER_KERNELS})
list(TRANSFORM HAIRVK_RENDER_KERNELS_BY_ADDRESS APPEND "+MODEL_ARRAYS_BY_ADDRESS")
list(APPEND HAIRVK_RENDER_KERNELS ${HAIRVK_RENDER_KERNELS_BY_ADDRESS})
# hairvk_core is created after this file is included (its source list names
# HAIRVK_RENDER_SOURCES); link the libraries once it exists.
cmake_language(DEFER CALL target_link_libraries hairvk_core PUBLIC
  nlohmann_json::nlohmann_json OpenEXR::OpenEXR ZLIB::ZLIB)
