# The command line (host/cmd/cli.cpp): the parser in-process (every
# command's values, ranges, rules, --help, --version), the binary as a
# subprocess (options in any order, tradeoff --device cpu without Vulkan,
# each writer naming its output), and README's command list against --help
# (tools/check_cli_usage.py, with a self-test that plants drift).
hairvk_add_gtest(test_cli_parser test_cli_parser.cpp)
target_link_libraries(test_cli_parser PRIVATE hairvk_cli)
target_compile_definitions(test_cli_parser PRIVATE HAIRVK_VERSION="${PROJECT_VERSION}")
hairvk_add_gtest(test_cli_commands test_cli_commands.cpp)
target_compile_definitions(test_cli_commands PRIVATE HAIRVK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
                           HAIRVK_VERSION="${PROJECT_VERSION}")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Usage.ReadmeMatchesHelp
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_cli_usage.py $<TARGET_FILE:hairvk>
                 ${PROJECT_SOURCE_DIR}/README.md)
add_test(NAME Usage.CheckerFindsPlantedDrift
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_cli_usage.py --self-test
                 $<TARGET_FILE:hairvk> ${PROJECT_SOURCE_DIR}/README.md)
