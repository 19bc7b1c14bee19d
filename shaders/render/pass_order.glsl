// Which pixel each position of a pass traces. A chunk of the GPU renderer
// covers a run of positions; in the coarse-to-fine order every run from the
// start of a pass reaches the whole image at some resolution, so a pass in
// progress (the preview's first frames) shows all of the picture, coarsely,
// instead of its top rows.
//
// Coarse to fine: the s-grid is the pixels whose x and y are multiples of
// s. The pass visits the 16384-grid (pixel 0), then for s = 8192, 4096, ...
// 1 the s-grid's pixels that no coarser grid holds, row by row; so its
// first grid(s) positions are the whole s-grid. A bijection of [0, W H)
// for any W, H up to 16384.

// Pixels of the s-grid of a `resolution` image.
SHARED_FN uint passGridPixels(uvec2 resolution, uint s) {
  return ((resolution.x + s - 1u) / s) * ((resolution.y + s - 1u) / s);
}

// pixelOrder: PASS_ORDER_ROW_MAJOR (the pixel is the position) or
// PASS_ORDER_COARSE_TO_FINE.
const uint PASS_ORDER_ROW_MAJOR = 0u;
const uint PASS_ORDER_COARSE_TO_FINE = 1u;

SHARED_FN uint passPixel(uint position, uvec2 resolution, uint pixelOrder) {
  if (pixelOrder == PASS_ORDER_ROW_MAJOR || position == 0u) return position;
  uint s = 8192u;
  while (position >= passGridPixels(resolution, s)) s /= 2u;
  // The position's index among the s-grid's pixels that the 2s-grid lacks:
  // first those of odd column and even row, then all of the odd rows.
  uint t = position - passGridPixels(resolution, 2u * s);
  uint columns = (resolution.x + s - 1u) / s;
  uint oddColumns = columns / 2u;
  uint evenRows = ((resolution.y + s - 1u) / s + 1u) / 2u;
  uint x;
  uint y;
  if (t < oddColumns * evenRows) {
    x = 2u * (t % oddColumns) + 1u;
    y = 2u * (t / oddColumns);
  } else {
    t -= oddColumns * evenRows;
    x = t % columns;
    y = 2u * (t / columns) + 1u;
  }
  return y * s * resolution.x + x * s;
}
