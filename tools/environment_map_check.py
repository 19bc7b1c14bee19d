"""Write the scenes that check environment-map orientation against Blender.

    python3 tools/environment_map_check.py DIR

DIR gets blocks.hdr (32x16: dim, with a white, a red and a green block, so
that a turn, a tilt or a mirror image each light a sphere differently) and
four scenes of a diffuse sphere under it: no rotation, `rotation_deg` 60, a
30-degree `transform` about +y as 3 rows, and a 30-degree tilt about +x as
16 numbers. Render each with hairvk and tools/cycles_render.py, then
compare with tools/compare_renders.py (docs/scene-format.md, "Environment
maps and Blender"):

    for s in none rot60 rows tilt; do
      hairvk render DIR/$s.json -o DIR/hairvk_$s.exr --device cpu
      blender -b --factory-startup -P tools/cycles_render.py -- DIR/$s.json -o DIR/cycles_$s.exr
      blender -b --factory-startup -P tools/compare_renders.py -- DIR/hairvk_$s.exr DIR/cycles_$s.exr --grid 3
    done
"""

import json
import math
import os
import sys


def rgbe(colour):
    """One Radiance RGBE texel: the mantissas share the largest's exponent."""
    largest = max(colour)
    if largest < 1e-32:
        return bytes(4)
    mantissa, exponent = math.frexp(largest)
    scale = mantissa * 256 / largest
    return bytes([int(c * scale) for c in colour] + [exponent + 128])


def block_map(width=32, height=16):
    out = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (height, width)
    for y in range(height):
        for x in range(width):
            colour = (0.03, 0.03, 0.03)
            if 4 <= x < 6 and 5 <= y < 7:
                colour = (60, 60, 60)
            if 20 <= x < 22 and y == 9:
                colour = (40, 2, 2)
            if x == 12 and y == 2:
                colour = (2, 30, 2)
            out += rgbe(colour)
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: environment_map_check.py DIR")
    directory = sys.argv[1]
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "blocks.hdr"), "wb") as f:
        f.write(block_map())
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    rotations = {
        "none": {},
        "rot60": {"rotation_deg": 60},
        "rows": {"transform": [[c, 0, s], [0, 1, 0], [-s, 0, c]]},
        "tilt": {"transform": [1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0, 0, 0, 0, 1]},
    }
    for name, rotation in rotations.items():
        light = {"type": "environment", "map": "blocks.hdr"}
        light.update(rotation)
        scene = {
            "camera": {"look_at": {"eye": [0, 0.5, 4], "target": [0, 0, 0], "up": [0, 1, 0]}, "vfov_deg": 40,
                       "resolution": [48, 48]},
            "film": {"spp": 256, "seed": 1},
            "integrator": {"max_depth": 4},
            "lights": [light],
            "materials": {"grey": {"type": "diffuse", "reflectance": [0.8, 0.8, 0.8]}},
            "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "grey"}],
        }
        with open(os.path.join(directory, name + ".json"), "w") as f:
            json.dump(scene, f, indent=1)


if __name__ == "__main__":
    main()
