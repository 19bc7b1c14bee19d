#!/usr/bin/python3
"""Adds a perceptual error to `hairvk tradeoff --images DIR` output: the mean
HDR-FLIP error (Andersson et al. 2021, NVIDIA's flip-evaluator package) of
each row's images against DIR/reference.exr. A row holds one image per seed
(`--seeds N`, ';' between); `flip` is the mean of their FLIP errors and
`flip_se` its standard error over the seeds (n - 1 in the variance; blank
for one seed), as hairvk tradeoff gives rel_mse and rel_mse_se.

usage: tools/flip_tradeoff.py TRADEOFF.csv IMAGES_DIR OUT.csv

flip-evaluator comes from PyPI (tools only; the renderer never needs it):
  python3 -m venv build/flip && build/flip/bin/pip install flip-evaluator numpy   # it needs numpy and does not pull it in
  build/flip/bin/python tools/flip_tradeoff.py ...
FLIP models a viewer at 67 pixels per degree, so tiny images are judged as
seen small; compare rows of one CSV with each other, not across sizes.
"""
import csv
import math
import os
import sys


def mean_and_standard_error(values):
    """The mean and its standard error (None for a single value)."""
    mean = sum(values) / len(values)
    if len(values) < 2:
        return mean, None
    variance = sum((v - mean) ** 2 for v in values) / (len(values) - 1)
    return mean, math.sqrt(variance / len(values))


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    try:
        import flip_evaluator
    except ImportError:
        sys.exit("flip_tradeoff.py: needs the flip-evaluator package (see --help text above)\n" + __doc__)
    table, images, out = sys.argv[1:]
    with open(table, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "image" not in rows[0] or not all(r["image"] for r in rows):
        sys.exit(f"{table}: expected hairvk tradeoff output written with --images")
    reference = os.path.join(images, "reference.exr")
    errors = {}  # by image: a knob at the scene's value shares the scene's renders
    for row in rows:
        values = []
        for image in row["image"].split(";"):
            if image not in errors:
                _, errors[image], _ = flip_evaluator.evaluate(reference, os.path.join(images, image), "HDR",
                                                              applyMagma=False)
            values.append(errors[image])
        mean, standard_error = mean_and_standard_error(values)
        row["flip"] = f"{mean:.6g}"
        row["flip_se"] = "" if standard_error is None else f"{standard_error:.6g}"
    with open(out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)


if __name__ == "__main__":
    main()
