#!/usr/bin/env python3
"""hairvk's principled_hair against Blender's Cycles, parameter set by parameter set.

    tools/cycles_table.py [--hairvk build/hairvk] [--blender blender] [--out DIR]
                          [--spp N] [--res WxH] [--sets NAME,NAME,...]
                          [--max-depth D] [--sun-only] [--offset-deg A]

For each parameter set below, writes a scene (scenes/bench/straight_peer.json's
model, camera and lights, ../shared/data/straight.hair beside the repository,
with a principled_hair material of those values), renders it with
`hairvk render --device cpu` and with tools/cycles_render.py, compares the
two with tools/compare_renders.py, and prints a Markdown table of the
per-channel differences of the hair-pixel means and the largest per-cell
difference (4 x 4 cells). docs/materials.md holds its output.

`--max-depth D` (1: direct light only) and `--sun-only` (no sky, the sun a
point: light sampling alone) take light paths apart, to find at which
bounce and by which sampling strategy the two renderers part. `--offset-deg A`
gives every set the cuticle tilt A (both renderers read it from the one
scene): 0 renders without tilt.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# name, principled_hair inputs (Blender's defaults for the rest).
SETS = [
    ("melanin 0.1", {"parametrization": "melanin", "melanin": 0.1, "melanin_redness": 0}),
    ("melanin 0.5", {"parametrization": "melanin", "melanin": 0.5, "melanin_redness": 0}),
    ("melanin 0.9", {"parametrization": "melanin", "melanin": 0.9, "melanin_redness": 0}),
    ("redness 0.5", {"parametrization": "melanin", "melanin": 0.5, "melanin_redness": 0.5}),
    ("redness 1", {"parametrization": "melanin", "melanin": 0.5, "melanin_redness": 1}),
    ("tint", {"parametrization": "melanin", "melanin": 0.3, "melanin_redness": 0.2, "tint": [1.0, 0.55, 0.7]}),
    ("coat 0.5", {"parametrization": "melanin", "melanin": 0.5, "melanin_redness": 0.5, "coat": 0.5}),
    ("random colour and roughness 0.5", {"parametrization": "melanin", "melanin": 0.5, "melanin_redness": 0.5,
                                         "random_color": 0.5, "random_roughness": 0.5}),
    ("direct colouring", {"parametrization": "color", "color": [0.65, 0.38, 0.2]}),
    ("absorption", {"parametrization": "absorption", "absorption_coefficient": [0.06, 0.1, 0.2]}),
    ("offset 6, roughness 0.2", {"parametrization": "melanin", "melanin": 0.3, "melanin_redness": 0.3,
                                 "roughness": 0.2, "offset_deg": 6}),
]


def run(command, log, program="cycles_table.py"):
    """Seconds `command` took, its output in `log`; exits naming `program` if it fails."""
    start = time.time()
    with open(log, "w") as out:
        code = subprocess.call(command, stdout=out, stderr=subprocess.STDOUT)
    if code != 0:
        sys.exit("%s: %s failed (exit %d); see %s" % (program, command[0], code, log))
    return time.time() - start


def straight_peer_scene(program):
    """scenes/bench/straight_peer.json as a dict and the path of its model (the shared straight.hair);
    exits naming `program` if the model is missing."""
    path = os.path.join(ROOT, "scenes", "bench", "straight_peer.json")
    with open(path) as f:
        scene = json.load(f)
    model = os.path.normpath(os.path.join(os.path.dirname(path), scene["objects"][0]["file"]))
    if not os.path.isfile(model):
        sys.exit(program + ": " + model + " is missing (the shared data beside the repository)")
    return scene, model


def render(args, command, image):
    """Seconds the render took; NaN when --reuse kept an earlier image."""
    if args.reuse and os.path.isfile(image):
        return float("nan")
    return run(command, image[:-4] + ".log")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--hairvk", default=os.path.join(ROOT, "build", "hairvk"))
    parser.add_argument("--blender", default="blender")
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "cycles_table"))
    parser.add_argument("--spp", type=int, default=32)
    parser.add_argument("--res", default="128x128")
    parser.add_argument("--sets", help="comma-separated names of the sets to run (default: all)")
    parser.add_argument("--reuse", action="store_true", help="keep renders already in --out")
    parser.add_argument("--cycles-only", action="store_true", help="render with Cycles only (e.g. ahead of a build)")
    parser.add_argument("--max-depth", type=int, help="the scene's max_depth instead (1: direct light only)")
    parser.add_argument("--sun-only", action="store_true",
                        help="light by the sun alone, as a point (no sky): direct light by light sampling alone")
    parser.add_argument("--offset-deg", type=float,
                        help="every set's offset_deg instead (0: no cuticle tilt), in both renderers")
    args = parser.parse_args()
    if args.max_depth is not None and args.max_depth < 1:
        sys.exit("cycles_table.py: --max-depth must be at least 1, got %d" % args.max_depth)
    # Names are split at commas not followed by a space: "offset 6, roughness 0.2" is one name.
    wanted = set(re.split(r",(?! )", args.sets)) if args.sets else None
    if wanted and wanted - {name for name, _ in SETS}:
        sys.exit("cycles_table.py: no set named %s" % ", ".join(sorted(wanted - {name for name, _ in SETS})))
    base, model = straight_peer_scene("cycles_table.py")
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for name, inputs in SETS:
        if wanted and name not in wanted:
            continue
        stem = os.path.join(args.out, name.replace(" ", "_").replace(",", ""))
        scene = dict(base)
        scene["comment"] = "cycles_table.py: " + name
        if args.offset_deg is not None:
            inputs = dict(inputs, offset_deg=args.offset_deg)
        scene["materials"] = {"hair": dict({"type": "principled_hair"}, **inputs)}
        scene["objects"] = [dict(base["objects"][0], file=model)]
        if args.max_depth is not None:
            scene["integrator"] = dict(base.get("integrator", {}), max_depth=args.max_depth)
        if args.sun_only:
            scene["lights"] = [dict(light, angular_diameter_deg=0) for light in base["lights"]
                               if light["type"] == "directional"]
        with open(stem + ".json", "w") as f:
            json.dump(scene, f, indent=1)
        theirs = render(args, [args.blender, "-b", "--factory-startup", "-P", os.path.join(ROOT, "tools", "cycles_render.py"),
                         "--", stem + ".json", "-o", stem + "_cycles.exr", "--spp", str(args.spp), "--res", args.res],
                        stem + "_cycles.exr")
        if args.cycles_only:
            continue
        ours = render(args, [args.hairvk, "render", stem + ".json", "-o", stem + "_hairvk.exr", "--spp", str(args.spp),
                      "--res", args.res, "--device", "cpu"], stem + "_hairvk.exr")
        run([args.blender, "-b", "--factory-startup", "-P", os.path.join(ROOT, "tools", "compare_renders.py"), "--",
             stem + "_hairvk.exr", stem + "_cycles.exr", "--json", stem + "_compare.json"], stem + "_compare.log")
        with open(stem + "_compare.json") as f:
            result = json.load(f)
        rows.append((name, inputs, result, ours, theirs))
        print("%s: %s (hairvk %.0f s, Cycles %.0f s)" % (
            name, " ".join("%+.1f%%" % (100 * d) for d in result["difference"]), ours, theirs), flush=True)
    print()
    print("| set | inputs | hair px | Cycles mean R, G, B | hairvk - Cycles, R / G / B | largest cell |")
    print("|---|---|---|---|---|---|")
    for name, inputs, result, _, _ in rows:
        shown = ", ".join("%s %s" % (k, v) for k, v in inputs.items() if k != "parametrization")
        print("| %s | %s | %d | %s | %s | %.1f%% |" % (
            name, shown, result["hair_pixels"], ", ".join("%.4f" % x for x in result["cycles_mean"]),
            " / ".join("%+.1f%%" % (100 * d) for d in result["difference"]), 100 * result["worst_region_difference"]))


if __name__ == "__main__":
    main()
