#!/usr/bin/python3
"""Plots `hairvk tradeoff` CSV: error against sampling seconds, log-log, one
series per knob, each point labelled with its setting, the Pareto front (no
other setting is both faster and more accurate, by their means) as a line,
and for relative MSE the reference's own noise as a dashed floor. Rows of
`--seeds N` (N > 1) get error bars: vertically the standard error of the
mean error (METRIC_se), horizontally the standard deviation of the seconds
(seconds_std, which the machine's load spreads).

usage: tools/plot_tradeoff.py TRADEOFF.csv OUT.png [METRIC]

METRIC is a CSV column: rel_mse (the default) or flip (tools/flip_tradeoff.py).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def pareto_front(points):
    """Points (seconds, error) that no other point beats in both."""
    front = []
    best_error = float("inf")
    for seconds, error in sorted(points):
        if error < best_error:
            front.append((seconds, error))
            best_error = error
    return front


def spread(row, column):
    """The row's spread in `column`, 0 where it has none (one seed, or a CSV
    from before --seeds)."""
    value = row.get(column, "")
    return float(value) if value else 0.0


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    metric = sys.argv[3] if len(sys.argv) == 4 else "rel_mse"
    with open(sys.argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{sys.argv[1]}: no rows")
    if metric not in rows[0]:
        sys.exit(f"{sys.argv[1]}: no column {metric}")
    figure, axes = plt.subplots(figsize=(8, 6))
    knobs = sorted({r["knob"] for r in rows}, key=[r["knob"] for r in rows].index)
    for knob in knobs:
        series = [r for r in rows if r["knob"] == knob]
        xs = [float(r["seconds"]) for r in series]
        ys = [float(r[metric]) for r in series]
        axes.errorbar(xs, ys, yerr=[spread(r, metric + "_se") for r in series],
                      xerr=[spread(r, "seconds_std") for r in series], fmt="o-" if knob == "spp" else "o",
                      label=knob, markersize=4, capsize=2, elinewidth=0.8)
        for r, x, y in zip(series, xs, ys):
            axes.annotate(r["value"], (x, y), fontsize=6, xytext=(3, 2), textcoords="offset points")
    front = pareto_front([(float(r["seconds"]), float(r[metric])) for r in rows])
    axes.plot([p[0] for p in front], [p[1] for p in front], "k-", linewidth=0.8, label="Pareto front")
    if metric == "rel_mse":
        axes.axhline(float(rows[0]["reference_rel_mse"]), color="gray", linestyle="--", linewidth=0.8,
                     label="reference noise")
    seeds = rows[0].get("seeds", "1")
    axes.set_xscale("log")
    axes.set_yscale("log")
    bars = seeds != "1"
    axes.set_xlabel("sampling seconds" + (" (mean, bars: standard deviation)" if bars else ""))
    axes.set_ylabel({"rel_mse": "relative MSE", "flip": "mean HDR-FLIP"}.get(metric, metric) +
                    " against the reference" + (" (mean, bars: standard error)" if bars else ""))
    axes.set_title(f"{rows[0]['scene']}: error against time per knob, {seeds} seed{'s' if bars else ''} a setting")
    axes.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
