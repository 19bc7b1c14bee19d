// Every file of hair geometry math shared by the GPU kernels and the C++
// reference, in dependency order (linear curves, boxes and nodes, cubic
// curves, build steps, traversal). No include guards: C++ includes this
// list once per precision (host/math/shader_math.h); kernels include it
// once, after glsl_prelude.glsl, having defined the buffer views and
// accessors that bvh_build.glsl and bvh_traverse.glsl describe.
#include "geometry/curve_intersect.glsl"
#include "geometry/bvh_node.glsl"
#include "geometry/curve_cubic.glsl"
#include "geometry/bvh_build.glsl"
#include "geometry/bvh_traverse.glsl"
