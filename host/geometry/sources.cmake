# Hair geometry: strands, the .hair loader, generators, the LBVH build.
# Paths are relative to the project root.
set(HAIRVK_GEOMETRY_SOURCES
  host/geometry/hair_model.cpp
  host/geometry/hair_file.cpp
  host/geometry/generators.cpp
  host/geometry/lbvh.cpp
)
set(HAIRVK_GEOMETRY_KERNELS)
