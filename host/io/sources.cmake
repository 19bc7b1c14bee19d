# File formats, one file each (and one fuzz target each, tests/fuzz.cmake):
# .hair, pbrt curves, OBJ, EXR/PNG, Radiance HDR, scene JSON, CSV, and the atomic output file they write
# through. nlohmann-json parses scenes; OpenEXR writes and reads EXR; libpng
# (Debian libpng-dev) writes PNG, the maintained library in place of a
# hand-written encoder.
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
set(HAIRVK_IO_SOURCES
  host/io/input_file.cpp
  host/io/output_file.cpp
  host/io/csv.cpp
  host/io/hair_file.cpp
  host/io/pbrt_curves.cpp
  host/io/obj_file.cpp
  host/io/image_io.cpp
  host/io/hdr_file.cpp
  host/io/scene.cpp
  host/io/scene_hash.cpp
)
set(HAIRVK_IO_LIBRARIES nlohmann_json::nlohmann_json OpenEXR::OpenEXR PNG::PNG)
