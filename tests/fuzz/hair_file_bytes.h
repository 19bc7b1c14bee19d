// .hair files for the fuzz seeds (make_fuzz_seeds) and the bad-input
// tests, written by io/hair_file.h's hairFileBytes.
#pragma once

#include "io/hair_file.h"

namespace hairvk::test {

using hairvk::HairFileContents;
using hairvk::hairFileBytes;

// Two strands of 3 and 2 points with every array.
inline HairFileContents twoStrandHair() {
  HairFileContents c;
  c.strandCount = 2;
  c.pointCount = 5;
  c.arrays = 0x1F;
  c.segments = {2, 1};
  c.points = {0, 0, 0, 0, 1, 0, 0, 2, 0.5f, 3, 0, 0, 3, 1, 0};
  c.thickness = {0.2f, 0.1f, 0.05f, 0.4f, 0.3f};
  c.transparency = {0, 0.5f, 1, 0.25f, 0};
  c.colors = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0.2f, 0.2f, 0.2f, 0.4f, 0.6f, 0.8f};
  return c;
}

}  // namespace hairvk::test
