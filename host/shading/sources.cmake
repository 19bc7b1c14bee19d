# Shading on the host: hair absorption from melanin or a colour, and the
# BSDF probe (the shared BSDF evaluated for a list of queries, CPU or GPU).
set(HAIRVK_SHADING_SOURCES
  host/shading/hair_params.cpp
  host/shading/bsdf_probe.cpp
)
set(HAIRVK_SHADING_KERNELS
  shaders/kernels/bsdf_probe.comp
)
