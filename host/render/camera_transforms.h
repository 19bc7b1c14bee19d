// Where a render's camera puts the world in its image, as the standard
// OpenEXR attributes worldToCamera and worldToNDC that pbrt-v4 writes
// (io/image_io.h, docs/outputs.md), so compositing tools can place it.
#pragma once

#include "io/image_io.h"
#include "io/scene.h"

namespace hairvk {

// The camera frame is the renderer's own (shaders/render/camera.glsl's
// pinholeCameraLookAt): +x the film's right, +y its up, +z towards the
// target. NDC follows pbrt-v4's perspective camera: 0.5 + 0.5 * the screen
// position, where the screen's shorter side spans [-1, 1] (+y up) and z
// is pbrt's depth between planes at kNdcNear and kNdcFar.
CameraTransforms cameraTransformsOf(const CameraDesc& camera);

constexpr double kNdcNear = 0.01;
constexpr double kNdcFar = 1000;

}  // namespace hairvk
