// Every file of math shared by the GPU kernels and the C++ reference, in
// dependency order. Shared files carry no include guards of their own
// because C++ includes this list once per precision (host/math/shader_math.h);
// kernels include this file once, after glsl_prelude.glsl.

// RENDER_FAULT, a test hook (tests/test_render_faults.cpp): one deliberate,
// plausible bug in the shared math, to prove that the renderer tests catch
// it. Render kernels declare it as a specialization constant
// (render_kernel_buffers.glsl, set from GpuRenderOptions::fault), C++ as a
// variable (host/math/glsl_prelude.h, set by renderCpu from
// CpuRenderOptions::fault); every other kernel gets 0 here, so its branches
// fold away and the BSDF probe compiles as without it.
#ifndef RENDER_FAULT_DECLARED
const uint RENDER_FAULT = 0u;
#endif
const uint RENDER_FAULT_NONE = 0u;
// hairScatter leaves TRT (p = 2) out of both the value and the pdf sum, as
// a lobe loop with a wrong bound or index would; sampling still picks it.
const uint RENDER_FAULT_DROP_TRT = 1u;
// A sphere light's solid-angle pdf is 2x too large, in sampleLight and
// lightPdf alike (the 1 / (2 pi (1 - cos)) of a cone with its 2 lost).
const uint RENDER_FAULT_SPHERE_PDF_DOUBLED = 2u;
// hairAttenuation takes the Fresnel reflectance F as 0 (every interface
// transmits fully): no R or TRT, TT unattenuated by (1 - F)^2.
const uint RENDER_FAULT_NO_FRESNEL = 3u;
#include "common/math_util.glsl"
#include "common/rng.glsl"
#include "bsdf/hair_bsdf.glsl"
#include "render/render_sampling.glsl"
#include "render/camera.glsl"
#include "render/lights.glsl"
#include "bsdf/diffuse_bsdf.glsl"
