# The hairvk executable: main, the argument parser and every command and
# benchmark. Nothing links these but the executable.
set(HAIRVK_COMMAND_SOURCES
  host/cmd/main.cpp
  host/cmd/cli.cpp
  host/cmd/command_line.cpp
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
