# The Python tools under tools/ that talk to other programs. Each test exits
# 77, which ctest reports as skipped (not passed), when what it needs is
# missing: blender on PATH (Debian's `blender`), usd-core for
# HAIRVK_USD_PYTHON (pip install usd-core; not a build dependency).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(HAIRVK_USD_PYTHON "${Python3_EXECUTABLE}" CACHE FILEPATH "Python with usd-core for the USD round-trip test")
add_test(NAME tools.cycles_render COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/cycles_tools_test.py)
add_test(NAME tools.usd_round_trip COMMAND ${HAIRVK_USD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/usd_round_trip.py)
# The numerical model of Cycles' hair closure behind docs/materials.md's tilt finding.
add_test(NAME tools.cycles_hair_sampling_check
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/cycles_hair_sampling_check_test.py)
# tools/flip_tradeoff.py's statistics and tools/plot_tradeoff.py's error bars.
add_test(NAME tools.tradeoff COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/tradeoff_tools_test.py)
set_tests_properties(tools.cycles_render tools.usd_round_trip PROPERTIES SKIP_RETURN_CODE 77)
set_tests_properties(tools.cycles_render PROPERTIES TIMEOUT 600)

# docs/scene.schema.json: every shipped scene valid; edits of a good scene
# judged valid or not by the schema as hairvk render judges them.
add_test(NAME tools.scene_schema COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_scene_schema.py
         ${PROJECT_SOURCE_DIR}/docs/scene.schema.json ${PROJECT_SOURCE_DIR}/scenes $<TARGET_FILE:hairvk>)
