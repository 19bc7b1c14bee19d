// One pixel sample traced to its end through the shared per-bounce steps.
// No include guard: render/cpu_renderer.cpp includes it once per precision,
// inside hairvk::f32 / hairvk::f64 after render/render_math.h.

struct PathSampleResult {
  Real3 radiance;
  uint32_t rays;
  uint32_t shadowRays;
  PrimaryAovs primary;  // of the camera ray's first hit
};

inline PathSampleResult tracePathSample(RenderSceneView view, PinholeCamera camera, RenderSettings settings,
                                        uvec2 pixel, uvec2 resolution, uint sampleIndex) {
  PathSampleResult result{Real3(0), 0, 0, {}};
  PathState state = pathStart(camera, pixel, resolution, sampleIndex, settings);
  while ((state.flags & PATH_ACTIVE) != 0u) {
    SurfaceHit hit = sceneClosestHit(view, state.origin, state.dir, REAL_MAX, state.ignorePrimitive);
    if (result.rays == 0) result.primary = primaryAovs(camera, state.dir, hit);
    ++result.rays;
    ShadeResult shaded = shadePath(view, settings, state, hit);
    state = shaded.state;
    if (shaded.shadow.requested) {
      ++result.shadowRays;
      const ShadowRequest& ray = shaded.shadow;
      state = pathResolveShadow(state, ray, sceneOccluded(view, ray.origin, ray.dir, ray.tMax, ray.ignorePrimitive));
    }
  }
  result.radiance = state.radiance;
  return result;
}

inline PinholeCamera cameraFor(const ::hairvk::CameraDesc& c) {
  return pinholeCameraLookAt(Real3(c.eye), Real3(c.target), Real3(c.up), Real(glm::radians(c.vfovDeg)),
                             Real(c.width) / Real(c.height));
}

// The camera's sampler and pixel filter into settings.
inline RenderSettings withPixelSampling(RenderSettings s, const ::hairvk::PixelSampling& sampling) {
  s.samplerKind = sampling.sampler == ::hairvk::SamplerKind::Sobol ? SAMPLER_SOBOL : SAMPLER_INDEPENDENT;
  s.pixelFilter = sampling.filter == ::hairvk::PixelFilterKind::Box        ? PIXEL_FILTER_BOX
                  : sampling.filter == ::hairvk::PixelFilterKind::Gaussian ? PIXEL_FILTER_GAUSSIAN
                                                                          : PIXEL_FILTER_BLACKMAN_HARRIS;
  s.pixelFilterWidth = Real(sampling.filterWidth);
  return s;
}

inline RenderSettings settingsFor(const ::hairvk::IntegratorDesc& integrator, uint32_t seed) {
  RenderSettings s = withPixelSampling(RenderSettings{}, ::hairvk::PixelSampling{});
  s.maxDepth = integrator.maxDepth;
  s.rouletteStartDepth = integrator.rouletteStartDepth;
  s.clampRadiance = Real(integrator.clamp);
  s.seed = seed;
  s.hairExplicitLobes = int(integrator.hairExplicitLobes);
  s.lightStrategy = integrator.lightStrategy == ::hairvk::LightStrategy::Mis         ? LIGHT_STRATEGY_MIS
                    : integrator.lightStrategy == ::hairvk::LightStrategy::LightOnly ? LIGHT_STRATEGY_LIGHT_ONLY
                                                                                   : LIGHT_STRATEGY_BSDF_ONLY;
  return s;
}
