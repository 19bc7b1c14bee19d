"""Compare a hairvk render with a Cycles render of the same scene.

    blender -b --factory-startup -P tools/compare_renders.py -- HAIRVK.exr CYCLES.exr
            [--grid N] [--min-coverage C] [--min-region-pixels P] [--json OUT.json]

CYCLES.exr is what tools/cycles_render.py writes: its alpha is the camera's
coverage of geometry, and the hair pixels are those covered at least
`--min-coverage` (default 0.99), so neither image's background enters the
means. Prints, per RGB channel, the mean over the hair pixels in each image
and hairvk's relative difference (hairvk / Cycles - 1) with its standard
error (from the per-pixel differences, for two independent renders), then the same for
each cell of a `--grid` x `--grid` split of the image (cells with fewer
than `--min-region-pixels` hair pixels are left out), and the largest cell
difference. `--json` writes the numbers too. Runs in Blender's Python (it
reads OpenEXR through Blender; plain Python otherwise, no numpy, which
Blender may not find); exits 2 on bad input.
"""

import argparse
import array
import json
import sys

import bpy


def fail(message):
    print("compare_renders.py: error: " + message, file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        image = bpy.data.images.load(path)
    except RuntimeError as e:
        fail(path + ": " + str(e))
    width, height = image.size
    if width == 0 or height == 0:
        fail(path + ": empty or unreadable image")
    pixels = array.array("f", bytes(4 * width * height * 4))
    image.pixels.foreach_get(pixels)
    return width, height, pixels


def relative(ours, theirs):
    return [float(o / t - 1) if t > 0 else float("nan") for o, t in zip(ours, theirs)]


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="compare_renders.py")
    parser.add_argument("hairvk")
    parser.add_argument("cycles")
    parser.add_argument("--grid", type=int, default=4)
    parser.add_argument("--min-coverage", type=float, default=0.99)
    parser.add_argument("--min-region-pixels", type=int, default=100)
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    (width, height, ours), (w2, h2, theirs) = load(args.hairvk), load(args.cycles)
    if (width, height) != (w2, h2):
        fail("the images differ in size: %dx%d and %dx%d" % (width, height, w2, h2))

    def means(rows, columns):
        """Per-channel means of both images over the hair pixels of a block, and their count."""
        sums, count = [0.0] * 6, 0
        for y in rows:
            for x in columns:
                i = 4 * (y * width + x)
                if theirs[i + 3] < args.min_coverage:
                    continue
                count += 1
                for c in range(3):
                    sums[c] += ours[i + c]
                    sums[3 + c] += theirs[i + c]
        return [s / max(count, 1) for s in sums[:3]], [s / max(count, 1) for s in sums[3:]], count

    def difference_standard_error(mean_difference, count):
        """Standard error of the hair means' difference per channel, for two independent renders:
        the per-pixel differences summed over 2x2 blocks (the pixel filter correlates neighbours),
        the blocks taken as independent (a cluster-sampling estimate around the mean difference)."""
        squares = [0.0] * 3
        for by in range(0, height, 2):
            for bx in range(0, width, 2):
                sums, n = [0.0] * 3, 0
                for y in range(by, min(by + 2, height)):
                    for x in range(bx, min(bx + 2, width)):
                        i = 4 * (y * width + x)
                        if theirs[i + 3] < args.min_coverage:
                            continue
                        n += 1
                        for c in range(3):
                            sums[c] += ours[i + c] - theirs[i + c]
                for c in range(3):
                    squares[c] += (sums[c] - n * mean_difference[c]) ** 2
        return [sq ** 0.5 / count for sq in squares]

    hairvk_mean, cycles_mean, count = means(range(height), range(width))
    if count == 0:
        fail(args.cycles + ": no pixel is covered by geometry (alpha >= %g)" % args.min_coverage)
    standard_error = difference_standard_error([a - b for a, b in zip(hairvk_mean, cycles_mean)], count)
    result = {"hair_pixels": count, "hairvk_mean": hairvk_mean, "cycles_mean": cycles_mean,
              "difference": relative(hairvk_mean, cycles_mean),
              "difference_standard_error": [e / t if t > 0 else float("nan") for e, t in zip(standard_error, cycles_mean)]}
    print("hair pixels: %d" % count)
    print("mean  hairvk %s  cycles %s  difference %s (standard error %s)" % (
        " ".join("%.4f" % x for x in hairvk_mean), " ".join("%.4f" % x for x in cycles_mean),
        " ".join("%+.1f%%" % (100 * x) for x in result["difference"]),
        " ".join("%.1f%%" % (100 * x) for x in result["difference_standard_error"])))
    regions, worst = [], 0.0
    for row in range(args.grid):
        for column in range(args.grid):
            # Row 0 of the grid is the image's top (Blender stores rows bottom-up).
            rows = range(height - (row + 1) * height // args.grid, height - row * height // args.grid)
            columns = range(column * width // args.grid, (column + 1) * width // args.grid)
            a, b, pixels = means(rows, columns)
            if pixels < args.min_region_pixels:
                continue
            d = relative(a, b)
            worst = max([worst] + [abs(x) for x in d])
            regions.append({"row": row, "column": column, "pixels": pixels, "difference": d})
            print("cell (%d, %d) %6d px  difference %s" % (row, column, pixels, " ".join("%+.1f%%" % (100 * x) for x in d)))
    result["regions"] = regions
    result["worst_region_difference"] = worst
    print("largest cell difference: %.1f%%" % (100 * worst))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
