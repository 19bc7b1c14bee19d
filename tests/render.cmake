# The renderer: scene files (good and bad), the white furnace and finite
# pixels on the CPU and GPU renderers, GPU against CPU images, image files,
# and `hairvk render` / `merge` as subprocesses (bad flags, Ctrl-C).
hairvk_add_gtest(test_render_scene test_render_scene.cpp)
# principled_hair: Blender's inputs converted as Cycles does (docs/materials.md).
hairvk_add_gtest(test_principled_hair test_principled_hair.cpp)
hairvk_add_gtest(test_render_cpu test_render_cpu.cpp)
hairvk_add_gtest(test_render_cli test_render_cli.cpp)
target_compile_definitions(test_render_cpu PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
target_compile_definitions(test_render_cli PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# The GPU wavefront renderer: the CPU reference, pool, chunks, restarts.
hairvk_add_gtest(test_render_gpu test_render_gpu.cpp)
target_compile_definitions(test_render_gpu PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# What every engine (CPU float, CPU double, GPU) passes: the white furnace,
# finite pixels on every shipped scene.
hairvk_add_gtest(test_render_engines test_render_engines.cpp)
target_compile_definitions(test_render_engines PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# `hairvk bench render` bad flags as a subprocess.
hairvk_add_gtest(test_cli_bench_render test_cli_bench_render.cpp)
target_compile_definitions(test_cli_bench_render PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# Injected faults (RENDER_FAULT) fail the GPU-vs-CPU comparison; the error
# falls like 1/sqrt(spp).
hairvk_add_gtest(test_render_faults test_render_faults.cpp)
target_compile_definitions(test_render_faults PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# bench render --time-to-error's measures and the benchmark scenes' cameras
# (scenes/bench/straight_peer.json reads ../shared/data/straight.hair).
hairvk_add_gtest(test_render_measure test_render_measure.cpp)
target_compile_definitions(test_render_measure PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# hairvk render --checkpoint, --time-limit and --resume as subprocesses.
hairvk_add_gtest(test_render_farm test_render_farm.cpp)
target_compile_definitions(test_render_farm PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# The statistical check of a render split over a farm (tools/slurm_*.sh):
# run by tools/ci_slurm_test.sh on a real Slurm, and by test_farm_scripts
# on the same job scripts run by hand, with broken farms it must fail.
add_executable(hairvk_farm_check farm_check.cpp)
target_link_libraries(hairvk_farm_check PRIVATE hairvk_core)
add_test(NAME test_farm_scripts
  COMMAND ${PROJECT_SOURCE_DIR}/tests/farm_scripts_test.sh $<TARGET_FILE:hairvk> $<TARGET_FILE:hairvk_farm_check>
          ${PROJECT_SOURCE_DIR}/tools ${PROJECT_SOURCE_DIR}/scenes/furball.json)
# The Sobol sampler's nets and independence, the pixel filters' sampling,
# lights chosen uniformly or by power, a lit plane at 1 spp for every sampler
# and filter.
hairvk_add_gtest(test_sampler test_sampler.cpp)
target_compile_definitions(test_sampler PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# Environment maps: Radiance .hdr files, rotated maps (lookups, sampling, CPU and GPU).
hairvk_add_gtest(test_environment_map test_environment_map.cpp)
target_compile_definitions(test_environment_map PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
