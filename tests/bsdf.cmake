# Hair BSDF: integrals (furnace, pdf), sampling (chi-square, weights,
# finiteness) on the CPU, the GPU kernel against the CPU reference, and the
# `hairvk bsdf` command's handling of good and bad input.
hairvk_add_gtest(test_bsdf_integrals test_bsdf_integrals.cpp)
hairvk_add_gtest(test_bsdf_sampling test_bsdf_sampling.cpp)
hairvk_add_gtest(test_bsdf_gpu test_bsdf_gpu.cpp)
hairvk_add_gtest(test_cli_bsdf test_cli_bsdf.cpp)
