#!/usr/bin/env python3
"""ctest: tools/cycles_render.py and tools/compare_renders.py in Blender.

Renders a small hair scene (written here: 20 strands of a .hair file, a
sun and a sky, principled_hair) in Cycles, checks the image has hair
pixels, that a render compared with itself differs by 0 with a standard
error of 0 and with a darker material by less than 0, that a second seed
(rendered with the world left to BSDF sampling, `--world-sampling none`,
which for a constant sky changes nothing in expectation) differs by less
than 4 of its standard errors (two-sided, about 6e-5 for a normal
difference; seeded, so reproducible), that generated hair is refused with a
message, and that cycles_table.py refuses --max-depth 0 and an unknown set. Exits 77
(skipped) when blender is not on PATH."""

import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

TOOLS = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "tools")
sys.path.insert(0, TOOLS)
import hair_io  # noqa: E402

blender = shutil.which("blender")
if blender is None:
    print("skipped: blender is not installed (apt-get install blender)")
    sys.exit(77)


def blender_run(script, *args):
    return subprocess.run([blender, "-b", "--factory-startup", "-P", os.path.join(TOOLS, script), "--"] + list(args),
                          capture_output=True, text=True)


def check(condition, what):
    if not condition:
        sys.exit("failed: " + what)


with tempfile.TemporaryDirectory() as tmp:
    counts, points = [], []
    for i in range(20):
        strand = [(-0.5 + i / 19.0, 0.5 - 0.1 * k, 0.05 * math.sin(3 * k + i)) for k in range(11)]
        counts.append(len(strand))
        points.extend(strand)
    hair_io.write_hair(os.path.join(tmp, "tiny.hair"), counts, points, [0.05] * len(points))

    def scene(name, material, objects=None):
        desc = {"camera": {"look_at": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0]}, "vfov_deg": 30,
                           "resolution": [48, 48]},
                "film": {"spp": 4}, "integrator": {"max_depth": 8},
                "lights": [{"type": "directional", "direction": [-1, 1, 1.2], "irradiance": [3, 3, 3]},
                           {"type": "environment", "radiance": [0.5, 0.5, 0.5]}],
                "materials": {"h": material},
                "objects": objects or [{"type": "hair", "file": "tiny.hair", "curve_mode": "catmull-rom",
                                        "material": "h"}]}
        path = os.path.join(tmp, name + ".json")
        with open(path, "w") as f:
            json.dump(desc, f)
        return path

    light = scene("light", {"type": "principled_hair", "parametrization": "melanin", "melanin": 0.2})
    dark = scene("dark", {"type": "principled_hair", "parametrization": "melanin", "melanin": 0.9})
    for name, path in (("light", light), ("dark", dark)):
        r = blender_run("cycles_render.py", path, "-o", os.path.join(tmp, name + ".exr"), "--spp", "4")
        check(r.returncode == 0, "cycles_render.py %s: %s%s" % (name, r.stdout[-2000:], r.stderr[-2000:]))

    same = os.path.join(tmp, "same.json")
    r = blender_run("compare_renders.py", os.path.join(tmp, "light.exr"), os.path.join(tmp, "light.exr"), "--json", same)
    check(r.returncode == 0, "compare_renders.py: " + r.stderr)
    with open(same) as f:
        result = json.load(f)
    check(result["hair_pixels"] > 50, "only %d hair pixels" % result["hair_pixels"])
    check(result["difference"] == [0.0, 0.0, 0.0], "an image differs from itself: %s" % result["difference"])
    check(result["difference_standard_error"] == [0.0, 0.0, 0.0],
          "an image's difference from itself has a spread: %s" % result["difference_standard_error"])

    r = blender_run("cycles_render.py", light, "-o", os.path.join(tmp, "light2.exr"), "--spp", "4", "--seed", "2",
                    "--world-sampling", "none")
    check(r.returncode == 0, "cycles_render.py --seed 2 --world-sampling none: %s%s" % (r.stdout[-2000:], r.stderr[-2000:]))
    seeds = os.path.join(tmp, "seeds.json")
    r = blender_run("compare_renders.py", os.path.join(tmp, "light2.exr"), os.path.join(tmp, "light.exr"), "--json", seeds)
    check(r.returncode == 0, "compare_renders.py: " + r.stderr)
    with open(seeds) as f:
        result = json.load(f)
    check(all(e > 0 for e in result["difference_standard_error"]), "two seeds' difference has no spread: %s" % result)
    check(all(abs(d) < 4 * e for d, e in zip(result["difference"], result["difference_standard_error"])),
          "two seeds of one scene differ by 4 standard errors or more: %s" % result)

    darker = os.path.join(tmp, "darker.json")
    r = blender_run("compare_renders.py", os.path.join(tmp, "dark.exr"), os.path.join(tmp, "light.exr"), "--json", darker)
    check(r.returncode == 0, "compare_renders.py: " + r.stderr)
    with open(darker) as f:
        result = json.load(f)
    check(all(d < -0.3 for d in result["difference"]), "melanin 0.9 is not darker than 0.2: %s" % result["difference"])

    generated = scene("generated", {"type": "principled_hair"},
                      [{"type": "hair", "generator": {"type": "curly"}, "material": "h"}])
    r = blender_run("cycles_render.py", generated, "-o", os.path.join(tmp, "g.exr"))
    check(r.returncode != 0 and "generated hair is not carried over" in r.stderr, "generated hair: " + r.stderr[-500:])
r = subprocess.run([sys.executable, os.path.join(TOOLS, "cycles_table.py"), "--max-depth", "0"],
                   capture_output=True, text=True)
check(r.returncode != 0 and "--max-depth must be at least 1" in r.stderr, "cycles_table.py --max-depth 0: " + r.stderr)
r = subprocess.run([sys.executable, os.path.join(TOOLS, "cycles_table.py"), "--sets", "melanin 0.1,no such set"],
                   capture_output=True, text=True)
check(r.returncode != 0 and "no set named no such set" in r.stderr, "cycles_table.py --sets with an unknown name: " + r.stderr)
print("passed")
