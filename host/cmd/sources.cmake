# The hairvk executable: main and every command and benchmark. Nothing
# links these but the executable.
set(HAIRVK_COMMAND_SOURCES
  host/cmd/main.cpp
  host/cmd/cmd_devices.cpp
  host/cmd/cmd_bsdf.cpp
  host/cmd/bench_bsdf.cpp
  host/cmd/bench_trace.cpp
  host/cmd/cmd_render.cpp
  host/cmd/cmd_merge.cpp
  host/cmd/bench_render.cpp
  host/cmd/cmd_tradeoff.cpp
  host/cmd/cmd_preview.cpp
  host/cmd/cmd_convert.cpp
  host/cmd/cmd_info.cpp
)
# The command-line parser, which runs no command, and the text of a command
# line for the EXRs' metadata: the executable, its tests
# and the fuzz target (tests/fuzz/fuzz_cli.cpp) link it.
set(HAIRVK_CLI_SOURCES host/cmd/cli.cpp host/cmd/command_line.cpp)
