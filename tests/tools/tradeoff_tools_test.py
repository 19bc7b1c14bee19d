#!/usr/bin/env python3
"""ctest: the tools that read `hairvk tradeoff --seeds N` CSV.

flip_tradeoff.py's mean and standard error over seeds against Python's
statistics module (n - 1 in the variance, none for one seed);
plot_tradeoff.py draws a CSV with error bars (rel_mse_se, flip_se,
seconds_std), one of one seed whose spread cells are blank, and one from
before --seeds, and refuses a metric the CSV lacks. plot_tradeoff.py runs
by its #! line (Debian's python3 with python3-matplotlib, tools/install-deps.sh). FLIP itself
(flip-evaluator) is not needed here. tradeoff_table.py's Markdown rows,
its scene's-own marks and its refusals."""

import csv
import io
import math
import os
import statistics
import subprocess
import sys
import tempfile

TOOLS = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "tools")
sys.path.insert(0, TOOLS)
import flip_tradeoff  # noqa: E402
import tradeoff_table  # noqa: E402


def check(condition, what):
    if not condition:
        sys.exit("failed: " + what)


values = [0.031, 0.027, 0.035, 0.029]
mean, standard_error = flip_tradeoff.mean_and_standard_error(values)
check(math.isclose(mean, statistics.mean(values), rel_tol=1e-12), f"mean {mean}")
expected = statistics.stdev(values) / math.sqrt(len(values))
check(math.isclose(standard_error, expected, rel_tol=1e-12), f"standard error {standard_error}, not {expected}")
check(flip_tradeoff.mean_and_standard_error([0.5]) == (0.5, None), "one value has no standard error")

HEADER = ("scene,knob,value,engine,spp,seeds,seconds,seconds_std,setup_seconds,samples_per_second,rel_mse,"
          "rel_mse_se,reference_rel_mse,image,flip,flip_se\n")
SEEDS = HEADER + "".join(
    f"s,spp,{n},cpu-float,{n},4,{0.1 * n},{0.01 * n},0.2,1000,{0.5 / n},{0.05 / n},0.001,a.exr;b.exr,{0.2 / n},{0.01 / n}\n"
    for n in (1, 2, 4)) + "s,sampler,independent,cpu-float,2,4,0.2,0.02,0.2,1000,0.3,0.02,0.001,c.exr;d.exr,0.12,0.01\n"
ONE_SEED = HEADER + "s,spp,1,cpu-float,1,1,0.1,,0.2,1000,0.5,,0.001,a.exr,0.2,\n" + \
    "s,spp,2,cpu-float,2,1,0.2,,0.2,1000,0.25,,0.001,b.exr,0.1,\n"
BEFORE_SEEDS = "scene,knob,value,engine,spp,seconds,setup_seconds,samples_per_second,rel_mse,reference_rel_mse,image\n" + \
    "s,spp,1,gpu,1,0.1,0.2,1000,0.5,0.001,a.exr\ns,spp,2,gpu,2,0.2,0.2,1000,0.25,0.001,b.exr\n"

with tempfile.TemporaryDirectory() as tmp:
    for name, text, metrics in (("seeds", SEEDS, ("rel_mse", "flip")), ("one_seed", ONE_SEED, ("rel_mse", "flip")),
                                ("before_seeds", BEFORE_SEEDS, ("rel_mse",))):
        table = os.path.join(tmp, name + ".csv")
        with open(table, "w") as f:
            f.write(text)
        for metric in metrics:
            png = os.path.join(tmp, f"{name}_{metric}.png")
            run = subprocess.run([os.path.join(TOOLS, "plot_tradeoff.py"), table, png, metric],
                                 capture_output=True, text=True)
            check(run.returncode == 0, f"plot_tradeoff.py {name} {metric}: {run.stderr}")
            check(os.path.getsize(png) > 0, f"{png} written")
    run = subprocess.run([os.path.join(TOOLS, "plot_tradeoff.py"), os.path.join(tmp, "before_seeds.csv"),
                          os.path.join(tmp, "x.png"), "flip"], capture_output=True, text=True)
    check(run.returncode != 0 and "no column flip" in run.stderr, f"refuses a missing metric: {run.stderr}")
    check(not os.path.exists(os.path.join(tmp, "x.png")), "no plot for a missing metric")
# tradeoff_table.py: the scene's own setting is the render other knobs reuse
# (its images in several rows); one seed's blank spreads print as '-'.
REUSED = HEADER + "s,spp,4,cpu-float,4,4,1.5,0.1,0.2,1000,0.09,0.002,0.001,spp_4_seed1.exr;spp_4_seed2.exr,0.057,0.0001\n" + \
    "s,spp,8,cpu-float,8,4,3.0,0.2,0.2,1000,0.045,0.001,0.001,spp_8_seed1.exr;spp_8_seed2.exr,0.047,0.0001\n" + \
    "s,sampler,sobol,cpu-float,4,4,1.5,0.1,0.2,1000,0.09,0.002,0.001,spp_4_seed1.exr;spp_4_seed2.exr,0.057,0.0001\n"
lines = tradeoff_table.table(list(csv.DictReader(io.StringIO(REUSED)))).splitlines()
check(lines[2] == "| spp | 4 (scene's own) | 0.09 ± 0.002 | 0.057 ± 0.0001 | 1.50 ± 0.10 |", "reused row: " + lines[2])
check(lines[3] == "| spp | 8 | 0.045 ± 0.001 | 0.047 ± 0.0001 | 3.00 ± 0.20 |", "own render: " + lines[3])
check(lines[4].startswith("| sampler | sobol (scene's own) |"), "the reusing row: " + lines[4])
lines = tradeoff_table.table(list(csv.DictReader(io.StringIO(ONE_SEED)))).splitlines()
check(lines[2] == "| spp | 1 | 0.5 ± - | 0.2 ± - | 0.10 ± - |", "one seed: " + lines[2])
with tempfile.TemporaryDirectory() as tmp:
    bad = os.path.join(tmp, "bad.csv")
    with open(bad, "w") as f:
        f.write("knob,value\nspp,1\n")
    for arguments, message in (([bad], "not hairvk tradeoff CSV (no column seconds, rel_mse, image)"),
                               ([os.path.join(tmp, "missing.csv")], "No such file")):
        run = subprocess.run([sys.executable, os.path.join(TOOLS, "tradeoff_table.py")] + arguments,
                             capture_output=True, text=True)
        check(run.returncode != 0 and message in run.stderr, f"tradeoff_table.py refuses {arguments}: {run.stderr}")
print("ok")
