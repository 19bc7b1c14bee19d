# Hair geometry: loader, generators, ray-segment intersection, LBVH.
hairvk_add_gtest(test_geometry
  test_geometry_hair_file.cpp
  test_geometry_generators.cpp
  test_geometry_groom.cpp
  test_geometry_intersect.cpp
  test_geometry_bvh.cpp
  test_traversal_counts.cpp
)

# The GPU LBVH build and traversal against the CPU (needs the Vulkan device).
hairvk_add_gtest(test_geometry_gpu
  test_geometry_gpu.cpp
)

# The pbrt curves reader (Shape "curve", transforms, Include, messages).
hairvk_add_gtest(test_pbrt_curves test_pbrt_curves.cpp)

# Round cubic curves: Catmull-Rom / B-spline conversion, ray intersection.
hairvk_add_gtest(test_geometry_cubic test_geometry_cubic.cpp)

# `hairvk bench trace`'s flags, on a tiny model (needs the Vulkan device).
hairvk_add_gtest(test_cli_bench test_cli_bench.cpp)

# Embree's hits against ours on the same curves and rays, so bench trace's
# side-by-side rays/s compare the same work (only with HAIRVK_WITH_EMBREE).
if(HAIRVK_WITH_EMBREE)
  hairvk_add_gtest(test_embree_agreement test_embree_agreement.cpp)
endif()
