// The path tracer's shared math that reads the scene through accessors
// (scene_intersect.glsl), in dependency order. Included after
// shared_math.glsl and shared_geometry.glsl, by the render kernels (which
// define RenderSceneView and its accessors) and by host/render/render_math.h
// once per precision. Kept apart from the other two lists because kernels
// without a scene (the BSDF probe, the LBVH build) cannot declare the
// accessors.
#include "scene_intersect.glsl"
#include "environment_map.glsl"
#include "path_shade.glsl"
#include "pass_order.glsl"
