#!/usr/bin/env python3
"""Do each renderer's estimators agree with each other? hairvk's and Cycles' on the straight model.

    tools/cycles_estimator_check.py [--hairvk build/hairvk] [--blender blender] [--out DIR]
                                    [--spp 64] [--bsdf-spp 512] [--res 128x128] [--depths 1,2,4]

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
hairvk's MIS image. BSDF-sampled images take --bsdf-spp (a 20-degree source
found by BSDF sampling alone is noisy). Needs Blender 3.4 (`apt-get install
blender`); not part of the build or CI. Results: docs/materials.md.
"""

import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from environment_map_check import rgbe  # noqa: E402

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


def run(command, log):
    with open(log, "w") as out:
        code = subprocess.call(command, stdout=out, stderr=subprocess.STDOUT)
    if code != 0:
        sys.exit("cycles_estimator_check.py: %s failed (exit %d); see %s" % (command[0], code, log))


def hair_means(args, image, cycles_image):
    """Per-channel means of `image` over the hair pixels of `cycles_image` (its alpha)."""
    result = image[:-4] + "_means.json"
    run([args.blender, "-b", "--factory-startup", "-P", os.path.join(ROOT, "tools", "compare_renders.py"), "--",
         image, cycles_image, "--json", result], image[:-4] + "_means.log")
    with open(result) as f:
        return json.load(f)["hairvk_mean"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--hairvk", default=os.path.join(ROOT, "build", "hairvk"))
    parser.add_argument("--blender", default="blender")
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "cycles_estimators"))
    parser.add_argument("--spp", type=int, default=64)
    parser.add_argument("--bsdf-spp", type=int, default=512)
    parser.add_argument("--res", default="128x128")
    parser.add_argument("--depths", default="1,2,4")
    args = parser.parse_args()
    try:
        depths = [int(d) for d in args.depths.split(",")]
    except ValueError:
        sys.exit("cycles_estimator_check.py: --depths: expected integers separated by commas, got " + args.depths)
    if min(depths) < 1 or args.spp < 1 or args.bsdf_spp < 1:
        sys.exit("cycles_estimator_check.py: depths and sample counts must be at least 1")
    base_path = os.path.join(ROOT, "scenes", "bench", "straight_peer.json")
    with open(base_path) as f:
        base = json.load(f)
    model = os.path.normpath(os.path.join(os.path.dirname(base_path), base["objects"][0]["file"]))
    if not os.path.isfile(model):
        sys.exit("cycles_estimator_check.py: " + model + " is missing (the shared data beside the repository)")
    os.makedirs(args.out, exist_ok=True)
    sun = next(light for light in base["lights"] if light["type"] == "directional")
    disc_map(os.path.join(args.out, "disc.hdr"), sun["direction"])
    hairvk_kinds = (("hairvk MIS", "mis", args.spp), ("hairvk light only", "light", args.spp),
                    ("hairvk BSDF only", "bsdf", args.bsdf_spp))
    cycles_kinds = (("Cycles world sampled (MIS)", "auto", args.spp), ("Cycles world not sampled (BSDF only)", "none", args.bsdf_spp))
    print("| max depth | estimator | spp | hair mean R, G, B | vs hairvk MIS |")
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
            run([args.hairvk, "render", stem + ".json", "-o", stem + ".exr", "--res", args.res, "--device", "cpu"],
                stem + ".log")
            images.append((name, spp, stem + ".exr"))
        for name, sampling, spp in cycles_kinds:
            stem = os.path.join(args.out, "d%d_cycles_%s" % (depth, sampling))
            run([args.blender, "-b", "--factory-startup", "-P", os.path.join(ROOT, "tools", "cycles_render.py"), "--",
                 os.path.join(args.out, "d%d_hairvk_mis.json" % depth), "-o", stem + ".exr", "--spp", str(spp),
                 "--res", args.res, "--world-sampling", sampling], stem + ".log")
            images.append((name, spp, stem + ".exr"))
        mask = images[len(hairvk_kinds)][2]  # the world-sampled Cycles image's alpha
        means = [(name, spp, hair_means(args, image, mask)) for name, spp, image in images]
        reference = means[0][2]
        for name, spp, m in means:
            print("| %d | %s | %d | %s | %s |" % (depth, name, spp, ", ".join("%.4f" % x for x in m),
                                                 " / ".join("%+.1f%%" % (100 * (x / r - 1)) for x, r in zip(m, reference))),
                  flush=True)


if __name__ == "__main__":
    main()
