// Host definitions of the scene accessors that shaders/render/scene_intersect.glsl
// declares. No include guard: render/render_math.h includes this once per
// precision, after shared_render.glsl, inside hairvk::f32 / hairvk::f64.

SHARED_FN BvhView sceneHairBvh(RenderSceneView view) { return view.hair; }

SHARED_FN HairShading sceneHairShadingAt(RenderSceneView view, uint segment) {
  HairShading s;
  s.material = view.hairShading[segment].material;
  s.sigmaA = Real3(view.hairShading[segment].sigmaA);
  return s;
}

SHARED_FN uint sceneSphereCount(RenderSceneView view) { return view.sphereCount; }

SHARED_FN SceneSphere sceneSphereAt(RenderSceneView view, uint index) {
  const ::hairvk::SphereRecord& r = view.spheres[index];
  SceneSphere s;
  s.center = Real3(r.center);
  s.radius = Real(r.radius);
  s.material = r.material;
  s.light = r.light;
  return s;
}

SHARED_FN uint sceneTriangleCount(RenderSceneView view) { return view.triangleCount; }

SHARED_FN SceneTriangle sceneTriangleAt(RenderSceneView view, uint index) {
  const ::hairvk::TriangleRecord& r = view.triangles[index];
  SceneTriangle t;
  t.p0 = Real3(r.p0);
  t.p1 = Real3(r.p1);
  t.p2 = Real3(r.p2);
  t.material = r.material;
  return t;
}

SHARED_FN uint sceneLightCount(RenderSceneView view) { return view.lightCount; }

SHARED_FN Light sceneLightAt(RenderSceneView view, uint index) {
  const ::hairvk::LightRecord& r = view.lights[index];
  Light l;
  l.type = r.type;
  l.radiance = Real3(r.radiance);
  l.direction = Real3(r.direction);
  l.oneMinusCosMax = Real(r.oneMinusCosMax);
  l.center = Real3(r.center);
  l.radius = Real(r.radius);
  l.selectionProbability = Real(r.selectionProbability);
  l.selectionCdf = Real(r.selectionCdf);
  return l;
}

SHARED_FN Material sceneMaterialAt(RenderSceneView view, uint index) {
  const ::hairvk::MaterialRecord& r = view.materials[index];
  Material m;
  m.type = r.type;
  m.eta = Real(r.eta);
  m.betaM = Real(r.betaM);
  m.betaN = Real(r.betaN);
  m.betaR = Real(r.betaR);
  m.alpha = Real(r.alpha);
  m.color = Real3(r.color);
  return m;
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
