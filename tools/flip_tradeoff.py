#!/usr/bin/python3
"""Adds a perceptual error to `hairvk tradeoff --images DIR` output: the mean
HDR-FLIP error (Andersson et al. 2021, NVIDIA's flip-evaluator package) of
each row's image against DIR/reference.exr, as a `flip` column.

usage: tools/flip_tradeoff.py TRADEOFF.csv IMAGES_DIR OUT.csv

flip-evaluator comes from PyPI (tools only; the renderer never needs it):
  python3 -m venv build/flip && build/flip/bin/pip install flip-evaluator
  build/flip/bin/python tools/flip_tradeoff.py ...
FLIP models a viewer at 67 pixels per degree, so tiny images are judged as
seen small; compare rows of one CSV with each other, not across sizes.
"""
import csv
import os
import sys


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
    for row in rows:
        _, mean_error, _ = flip_evaluator.evaluate(reference, os.path.join(images, row["image"]), "HDR",
                                                   applyMagma=False)
        row["flip"] = f"{mean_error:.6g}"
    with open(out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)


if __name__ == "__main__":
    main()
