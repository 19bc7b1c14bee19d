// Reader for Cem Yuksel's .hair format (www.cemyuksel.com/research/hairmodels).
#pragma once

#include <string>
#include <string_view>

#include "geometry/hair_model.h"

namespace hairvk {

// Loads a .hair file. Radii are half the thickness (a diameter). When the
// file has a colour array a strand's colour is the mean of its points'
// colours; without one, strandColor is empty. The transparency array is
// checked (finite, in [0, 1]) but not kept. Throws InputError naming the file
// and the problem for a missing or unreadable file, a wrong magic, a
// truncated file or one with trailing bytes, counts that disagree with each
// other or overflow, zero strands, no points array, and NaN, infinite or
// negative values.
HairModel loadHairFile(const std::string& path);

// The same for a .hair file's bytes already in memory; `name` is the file
// named in messages.
HairModel parseHairFile(std::string_view bytes, const std::string& name);

}  // namespace hairvk
