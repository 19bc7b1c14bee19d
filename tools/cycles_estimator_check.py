#!/usr/bin/env python3
"""Do each renderer's estimators agree with each other? hairvk's and Cycles' on the straight model.

    tools/cycles_estimator_check.py [--hairvk build/hairvk] [--blender blender] [--out DIR]
                                    [--spp 64] [--bsdf-spp 512] [--res 128x128] [--depths 1,2,4] [--reuse]

The scene is scenes/bench/straight_peer.json (Cem Yuksel's straight model,
../shared/data/straight.hair, as Catmull-Rom curves) with light hair
(sigma_a (0.06, 0.10, 0.20), beta_m = beta_n = 0.3, eta 1.55) and no cuticle
tilt, lit by one environment map: a disc 20 degrees across around the
bench sun's direction (-1, -1, 1.2), of irradiance 3, black elsewhere
(a Radiance .hdr written here). A map, unlike a sun, can be reached both
ways in both renderers, so one image per estimator:

- hairvk: MIS (`light_sampling` "mis"), light sampling alone ("light"),
  BSDF sampling alone ("bsdf"), each at every depth of --depths;
- Cycles (tools/cycles_render.py): the world light-sampled with MIS
  (Blender's default) and not sampled (`--world-sampling none`: BSDF
  sampling alone), at the same depths.

Unbiased estimators of one renderer must agree within the noise. The
table gives each image's mean over the hair pixels (Cycles' alpha >= 0.99,
tools/compare_renders.py) per channel, and each one's difference from
Cycles' world-sampled image with the standard error of that difference
(compare_renders.py's, from the per-pixel differences), so two estimators
of one renderer are compared through their rows. BSDF-sampled images take
--bsdf-spp (a 20-degree source found by BSDF sampling alone is noisy).
`--reuse` keeps the renders already in --out. Needs Blender 3.4 (`apt-get install
blender`); not part of the build or CI. Results: docs/materials.md.
"""

import argparse
import json
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from environment_map_check import rgbe  # noqa: E402
from cycles_table import run, straight_peer_scene  # noqa: E402

PROGRAM = "cycles_estimator_check.py"

DISC_DEG = 20.0
IRRADIANCE = 3.0


def disc_map(path, direction, width=1024, height=512):
    """An equirectangular .hdr, black but for a disc of DISC_DEG around `direction` whose texels
    (constant radiance) give IRRADIANCE at normal incidence. hairvk's map frame (docs/scene-format.md):
    row v = acos(y) / pi from the top, column u = atan2(z, x) / 2 pi; the identity rotation."""
    norm = math.sqrt(sum(c * c for c in direction))
    d = [c / norm for c in direction]
    cos_edge = math.cos(math.radians(DISC_DEG / 2))
    inside, solid_angle = [], 0.0
    for row in range(height):
        theta = (row + 0.5) / height * math.pi
        for column in range(width):
            phi = (column + 0.5) / width * 2 * math.pi
            texel = (math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi))
            if sum(a * b for a, b in zip(texel, d)) >= cos_edge:
                inside.append((row, column))
                solid_angle += math.sin(theta) * (math.pi / height) * (2 * math.pi / width)
    radiance = IRRADIANCE / solid_angle
    bright, dark = rgbe((radiance,) * 3), bytes(4)
    texels = bytearray(dark * (width * height))
    for row, column in inside:
        i = 4 * (row * width + column)
        texels[i:i + 4] = bright
    with open(path, "wb") as f:
        f.write(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (height, width))
        f.write(bytes(texels))


def run_unless_kept(command, log, reuse_image=None):
    """Runs `command` unless --reuse keeps `reuse_image` from an earlier run."""
    if not (reuse_image and os.path.isfile(reuse_image)):
        run(command, log, PROGRAM)


def hair_means(args, image, cycles_image):
    """Per-channel means of `image` over the hair pixels of `cycles_image` (its alpha), and the relative
    difference from `cycles_image` with its standard error."""
    result = image[:-4] + "_means.json"
    run([args.blender, "-b", "--factory-startup", "-P", os.path.join(ROOT, "tools", "compare_renders.py"), "--",
         image, cycles_image, "--json", result], image[:-4] + "_means.log", PROGRAM)
    with open(result) as f:
        result = json.load(f)
    return result["hairvk_mean"], result["difference"], result["difference_standard_error"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--hairvk", default=os.path.join(ROOT, "build", "hairvk"))
    parser.add_argument("--blender", default="blender")
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "cycles_estimators"))
    parser.add_argument("--spp", type=int, default=64)
    parser.add_argument("--bsdf-spp", type=int, default=512)
    parser.add_argument("--res", default="128x128")
    parser.add_argument("--depths", default="1,2,4")
    parser.add_argument("--reuse", action="store_true", help="keep renders already in --out")
    args = parser.parse_args()
    try:
        depths = [int(d) for d in args.depths.split(",")]
    except ValueError:
        sys.exit(PROGRAM + ": --depths: expected integers separated by commas, got " + args.depths)
    if min(depths) < 1 or args.spp < 1 or args.bsdf_spp < 1:
        sys.exit(PROGRAM + ": depths and sample counts must be at least 1")
    base, model = straight_peer_scene(PROGRAM)
    os.makedirs(args.out, exist_ok=True)
    sun = next(light for light in base["lights"] if light["type"] == "directional")
    disc_map(os.path.join(args.out, "disc.hdr"), sun["direction"])
    hairvk_kinds = (("hairvk MIS", "mis", args.spp), ("hairvk light only", "light", args.spp),
                    ("hairvk BSDF only", "bsdf", args.bsdf_spp))
    cycles_kinds = (("Cycles world sampled (MIS)", "auto", args.spp), ("Cycles world not sampled (BSDF only)", "none", args.bsdf_spp))
    print("| max depth | estimator | spp | hair mean R, G, B | vs Cycles world sampled, R / G / B (standard error) |")
    print("|---|---|---|---|---|")
    for depth in depths:
        images = []
        for name, sampling, spp in hairvk_kinds:
            stem = os.path.join(args.out, "d%d_hairvk_%s" % (depth, sampling))
            scene = dict(base, comment="cycles_estimator_check.py: " + name)
            scene["camera"] = dict(base["camera"])
            scene["film"] = dict(base["film"], spp=spp)
            scene["integrator"] = {"max_depth": depth, "light_sampling": sampling}
            scene["lights"] = [{"type": "environment", "map": "disc.hdr"}]
            scene["materials"] = {"hair": dict(base["materials"]["hair"], alpha_deg=0)}
            scene["objects"] = [dict(base["objects"][0], file=model)]
            with open(stem + ".json", "w") as f:
                json.dump(scene, f, indent=1)
            run_unless_kept([args.hairvk, "render", stem + ".json", "-o", stem + ".exr", "--res", args.res, "--device", "cpu"],
                stem + ".log", args.reuse and stem + ".exr")
            images.append((name, spp, stem + ".exr"))
        for name, sampling, spp in cycles_kinds:
            stem = os.path.join(args.out, "d%d_cycles_%s" % (depth, sampling))
            run_unless_kept([args.blender, "-b", "--factory-startup", "-P", os.path.join(ROOT, "tools", "cycles_render.py"), "--",
                 os.path.join(args.out, "d%d_hairvk_mis.json" % depth), "-o", stem + ".exr", "--spp", str(spp),
                 "--res", args.res, "--world-sampling", sampling], stem + ".log", args.reuse and stem + ".exr")
            images.append((name, spp, stem + ".exr"))
        mask = images[len(hairvk_kinds)][2]  # the world-sampled Cycles image's alpha
        for name, spp, image in images:
            mean, difference, error = hair_means(args, image, mask)
            print("| %d | %s | %d | %s | %s |" % (depth, name, spp, ", ".join("%.4f" % x for x in mean),
                                                 " / ".join("%+.1f%% (%.1f%%)" % (100 * d, 100 * e) for d, e in zip(difference, error))),
                  flush=True)


if __name__ == "__main__":
    main()
