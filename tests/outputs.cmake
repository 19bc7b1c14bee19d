# What hairvk writes for other tools (docs/outputs.md): EXR attributes
# (camera matrices against hand values and the renderer's rays), PNG read
# back by libpng, `hairvk convert` and `hairvk info`.
hairvk_add_gtest(test_outputs test_outputs.cpp)
target_compile_definitions(test_outputs PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
