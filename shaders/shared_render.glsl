// The path tracer's shared math that reads the scene through accessors
// (scene_intersect.glsl), in dependency order. Included after
// shared_math.glsl and shared_geometry.glsl, by the render kernels (which
// define RenderSceneView and its accessors) and by host/math/render_math.h
// once per precision. Kept apart from the other two lists because kernels
// without a scene (the BSDF probe, the LBVH build) cannot declare the
// accessors.
#include "render/scene_intersect.glsl"
#include "render/environment_map.glsl"
#include "render/path_shade.glsl"
#include "render/pass_order.glsl"
#include "render/primary_aovs.glsl"
