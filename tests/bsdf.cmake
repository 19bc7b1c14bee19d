# Hair BSDF: integrals (furnace, pdf), sampling (chi-square, weights,
# finiteness) on the CPU, and the GPU kernel against the CPU reference.
hairvk_add_gtest(test_bsdf_integrals test_bsdf_integrals.cpp)
