#!/usr/bin/env python3
"""ctest: .hair -> tools/hair_to_usd.py -> tools/usd_to_hair.py -> .hair.

Linear curves come back exactly (points, thickness, per-strand colours);
Catmull-Rom curves with pinned wrap pass through every original point at
each segment's start. Exits 77 (skipped) when usd-core is not installed."""

import os
import subprocess
import sys
import tempfile

TOOLS = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "tools")
sys.path.insert(0, TOOLS)
import hair_io  # noqa: E402

try:
    import pxr  # noqa: F401
except ImportError:
    print("skipped: usd-core is not installed for " + sys.executable + " (pip install usd-core)")
    sys.exit(77)


def run(*command):
    result = subprocess.run([sys.executable] + list(command), capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit("failed: %s\n%s%s" % (" ".join(command), result.stdout, result.stderr))
    return result


def check(condition, what):
    if not condition:
        sys.exit("failed: " + what)


with tempfile.TemporaryDirectory() as tmp:
    counts = [3, 5, 2]
    points = [(0.5 * i, 0.25 * i * i, -1.0 + i) for i in range(sum(counts))]
    thickness = [0.01 + 0.001 * i for i in range(sum(counts))]
    strand_colors = [(0.5, 0.25, 0.125), (1.0, 0.0, 0.5), (0.25, 0.75, 1.0)]
    colors = [c for c, n in zip(strand_colors, counts) for _ in range(n)]
    source = os.path.join(tmp, "in.hair")
    hair_io.write_hair(source, counts, points, thickness, colors)

    usd, back = os.path.join(tmp, "groom.usda"), os.path.join(tmp, "back.hair")
    run(os.path.join(TOOLS, "hair_to_usd.py"), source, usd)
    run(os.path.join(TOOLS, "usd_to_hair.py"), usd, back)
    c2, p2, t2, col2 = hair_io.read_hair(back)
    # The .hair arrays are float32 both ways, so the values return bit for bit.
    original = hair_io.read_hair(source)
    check(c2 == counts, "strand point counts %s != %s" % (c2, counts))
    check(p2 == original[1], "points differ")
    check(t2 == original[2], "thickness differs")
    check(col2 == original[3], "colours differ")

    run(os.path.join(TOOLS, "hair_to_usd.py"), source, usd, "--basis", "catmullRom")
    run(os.path.join(TOOLS, "usd_to_hair.py"), usd, back, "--pieces", "4")
    c3, p3, _, _ = hair_io.read_hair(back)
    check(c3 == [4 * (n - 1) + 1 for n in counts], "Catmull-Rom sample counts %s" % c3)
    first_in, first_out = 0, 0
    for n, m in zip(counts, c3):
        for k in range(n):
            a, b = original[1][first_in + k], p3[first_out + 4 * k]
            check(max(abs(x - y) for x, y in zip(a, b)) < 1e-5, "Catmull-Rom misses point %d: %s vs %s" % (k, a, b))
        first_in, first_out = first_in + n, first_out + m

    # --up y turns a Z-up stage's +z into +y.
    run(os.path.join(TOOLS, "hair_to_usd.py"), source, usd, "--up-axis", "Z")
    run(os.path.join(TOOLS, "usd_to_hair.py"), usd, back, "--up", "y")
    _, p4, _, _ = hair_io.read_hair(back)
    for a, b in zip(original[1], p4):
        check(max(abs(x - y) for x, y in zip((a[0], a[2], -a[1]), b)) < 1e-5, "up axis: %s -> %s" % (a, b))

    bad = subprocess.run([sys.executable, os.path.join(TOOLS, "usd_to_hair.py"), os.path.join(tmp, "none.usda"), back],
                         capture_output=True, text=True)
    check(bad.returncode == 2 and "cannot open the USD file" in bad.stderr, "a missing file: " + bad.stderr)
print("passed")
