// What the preview shows of a film whose first pass is in progress: the
// pixels it has reached (spread over the image, shaders/pass_order.glsl)
// stand in for their neighbours not yet reached, so the first frames show
// the whole scene coarsely instead of black.
#pragma once

#include "render/gpu_renderer.h"
#include "io/image_io.h"

namespace hairvk {

// The renderer's mean image with every pixel that holds no sample yet given
// the value of the nearest pixel of its row that does, or, in a row with
// none, of the nearest row that has some (its pixel of the same column).
// All black only while no pixel holds a sample.
RgbImage previewImage(const GpuRenderer& renderer);

}  // namespace hairvk
