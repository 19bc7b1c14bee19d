// Radiance RGBE images (.hdr), read as environment maps: a text header
// ("#?" program line, variables such as FORMAT=32-bit_rle_rgbe, a blank
// line), a resolution line, then scanlines, each either flat (4 bytes a
// pixel: red, green, blue mantissas and a shared exponent) or run-length
// encoded per component (the scheme Radiance writes since 1991). A texel
// (r, g, b, e) is (m + 0.5) 2^(e - 136) for each mantissa m, 0 when e = 0,
// as Radiance and Blender decode it; EXPOSURE is ignored, as Blender and
// most readers do. Every value is finite (at most 255.5 * 2^119).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "io/image_io.h"

namespace hairvk {

// Reads `path` (at most kMaxExrFileBytes, at most kMaxExrSide a side):
// orientation "-Y H +X W" (top row first) or "+Y H +X W" (bottom row
// first); transposed or mirrored columns and XYZE images are refused. A
// malformed or truncated file throws InputError naming the file and the
// problem; its dimensions are checked against the bytes the file holds
// before the image is allocated.
RgbImage readHdr(const std::string& path);

// The same for a file's bytes already in memory; `name` is the file named
// in errors.
RgbImage parseHdr(std::string_view bytes, const std::string& name);

// The size a .hdr file's header declares, from its first bytes (to the
// resolution line); none when they hold no valid header (parseHdr names the
// problem). What the host memory plan counts before the image is read.
std::optional<ImageSize> hdrImageSize(std::string_view headerBytes);

}  // namespace hairvk
