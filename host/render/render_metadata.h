// What a render's EXR says about it (io/image_io.h, docs/outputs.md): the
// scene, samples, time and command line, and where its camera puts the world
// in the image, as the standard OpenEXR attributes worldToCamera and
// worldToNDC that pbrt-v4 writes, so compositing tools can place it.
#pragma once

#include <cstdint>
#include <string>

#include "io/image_io.h"
#include "io/scene.h"

namespace hairvk {

// An image of `scene` as rendered (its camera and size, sampler and pixel
// filter) with `spp` samples per pixel from `seed` in `seconds`, made by
// `commandLine`. The scene hash is the caller's to set (sceneHash reads
// every file of the scene).
ImageMetadata renderMetadata(const Scene& scene, uint32_t spp, uint32_t seed, double seconds,
                             const std::string& commandLine);

// The camera frame is the renderer's own (shaders/render/camera.glsl's
// pinholeCameraLookAt): +x the film's right, +y its up, +z towards the
// target. NDC follows pbrt-v4's perspective camera: 0.5 + 0.5 * the screen
// position, where the screen's shorter side spans [-1, 1] (+y up) and z
// is pbrt's depth between planes at kNdcNear and kNdcFar.
CameraTransforms cameraTransformsOf(const CameraDesc& camera);

constexpr double kNdcNear = 0.01;
constexpr double kNdcFar = 1000;

}  // namespace hairvk
