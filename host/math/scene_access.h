// Host definitions of the scene accessors that shaders/render/scene_intersect.glsl
// declares. No include guard: render/render_math.h includes this once per
// precision, after shared_render.glsl, inside hairvk::f32 / hairvk::f64.

SHARED_FN BvhView sceneHairBvh(RenderSceneView view) { return view.hair; }

SHARED_FN HairShading sceneHairShadingAt(RenderSceneView view, uint segment) {
  return hairShadingFromRecord(view.hairShading[segment]);
}

SHARED_FN uint sceneSphereCount(RenderSceneView view) { return view.sphereCount; }

SHARED_FN SceneSphere sceneSphereAt(RenderSceneView view, uint index) { return sphereFromRecord(view.spheres[index]); }

SHARED_FN uint sceneTriangleCount(RenderSceneView view) { return view.triangleCount; }

SHARED_FN SceneTriangle sceneTriangleAt(RenderSceneView view, uint index) {
  return triangleFromRecord(view.triangles[index]);
}

SHARED_FN uint sceneLightCount(RenderSceneView view) { return view.lightCount; }

SHARED_FN Light sceneLightAt(RenderSceneView view, uint index) { return lightFromRecord(view.lights[index]); }

SHARED_FN Material sceneMaterialAt(RenderSceneView view, uint index) {
  return materialFromRecord(view.materials[index]);
}

SHARED_FN uint sceneEnvironmentWidth(RenderSceneView view) { return view.environmentWidth; }

SHARED_FN uint sceneEnvironmentHeight(RenderSceneView view) { return view.environmentHeight; }

SHARED_FN Real3 sceneEnvironmentTexel(RenderSceneView view, uint column, uint row) {
  const glm::vec4& t = view.environmentTexels[size_t(row) * view.environmentWidth + column];
  return Real3(t.x, t.y, t.z);
}

SHARED_FN Real sceneEnvironmentRowCdf(RenderSceneView view, uint index) { return Real(view.environmentRowCdf[index]); }

SHARED_FN Real sceneEnvironmentColumnCdf(RenderSceneView view, uint row, uint index) {
  return Real(view.environmentColumnCdf[size_t(row) * (view.environmentWidth + 1) + index]);
}
