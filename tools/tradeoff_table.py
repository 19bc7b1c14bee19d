#!/usr/bin/env python3
"""Prints `hairvk tradeoff` CSV (with tools/flip_tradeoff.py's columns, or
without them) as the Markdown table docs/tradeoff.md shows: knob, setting,
relative MSE and FLIP each ± its standard error over the seeds, sampling
seconds ± their standard deviation. "(scene's own)" marks the setting the
scene already has: hairvk tradeoff renders it once and every knob at that
value reuses the render, so its images appear in more than one row.

usage: tools/tradeoff_table.py TRADEOFF.csv
"""
import csv
import sys

REQUIRED = ("knob", "value", "seconds", "rel_mse", "image")  # the spread columns came with --seeds


def number(cell, form="%.3g"):
    """The cell in `form`; '-' for a blank or missing one (one seed has no spread)."""
    return "-" if cell in ("", None) else form % float(cell)


def table(rows):
    uses = {}
    for row in rows:
        uses[row["image"]] = uses.get(row["image"], 0) + 1
    lines = ["| knob | setting | rel. MSE ± s.e. | FLIP ± s.e. | seconds ± s.d. |", "|---|---|---|---|---|"]
    for row in rows:
        setting = row["value"] + (" (scene's own)" if uses[row["image"]] > 1 else "")
        flip = "%s ± %s" % (number(row["flip"]), number(row.get("flip_se"))) if row.get("flip") else "-"
        lines.append("| %s | %s | %s ± %s | %s | %s ± %s |" % (
            row["knob"], setting, number(row["rel_mse"]), number(row.get("rel_mse_se")), flip,
            number(row["seconds"], "%.2f"), number(row.get("seconds_std"), "%.2f")))
    return "\n".join(lines)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.strip().splitlines()[-1])
    path = sys.argv[1]
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as error:
        sys.exit("tradeoff_table.py: %s: %s" % (path, error.strerror))
    if not rows:
        sys.exit("tradeoff_table.py: %s: no rows" % path)
    missing = [column for column in REQUIRED if column not in rows[0]]
    if missing:
        sys.exit("tradeoff_table.py: %s: not hairvk tradeoff CSV (no column %s)" % (path, ", ".join(missing)))
    try:
        print(table(rows))
    except ValueError as error:
        sys.exit("tradeoff_table.py: %s: %s" % (path, error))


if __name__ == "__main__":
    main()
