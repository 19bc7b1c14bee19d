#!/usr/bin/env python3
"""ctest: tools/cycles_hair_sampling_check.py's model of Cycles' hair closure.

Untilted and uncoated, d'Eon's sampling is exact, so the model must find
every lobe's Mp integrating to 1 and the sampled sin(theta_i) matching the
lobe (chi-square over 40 bins below 1.6 per degree of freedom, about the 1%
point; 100,000 samples, seed 7); tilted by 6 degrees at theta_o 60 it must
find the eval's integral off 1 by more than 10% and the samples off the
lobes (chi-square above 10): the check can fail either way."""

import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "tools"))
import cycles_hair_sampling_check as check  # noqa: E402


def lobe_chi2(bsdf, rng, p):
    lobe, sin_i, _, _ = bsdf.sample(rng, 100000)
    observed, edges = np.histogram(sin_i[lobe == p], np.linspace(-1, 1, 41))
    fine = np.linspace(-1, 1, 40 * 400 + 1)
    centres = 0.5 * (fine[1:] + fine[:-1])
    expected = (bsdf.lobe_mp(p, centres, np.sqrt(1 - centres ** 2))).reshape(40, 400).sum(axis=1)
    expected *= observed.sum() / expected.sum()
    used = expected > 5
    return np.sum((observed[used] - expected[used]) ** 2 / expected[used]) / (used.sum() - 1)


rng = np.random.default_rng(7)
untilted = check.CyclesWhiteHair(math.radians(60), 0.5, 0.0)
tilted = check.CyclesWhiteHair(math.radians(60), 0.5, math.radians(6))
for p in range(4):
    if abs(untilted.lobe_mp_integral(p) - 1) > 1e-3:
        sys.exit("failed: untilted lobe %d's Mp integrates to %g" % (p, untilted.lobe_mp_integral(p)))
for p in range(3):
    chi2 = lobe_chi2(untilted, rng, p)
    if chi2 > 1.6:
        sys.exit("failed: untilted lobe %d's samples do not follow it (chi2/dof %g)" % (p, chi2))
f_integral = float(np.dot(tilted.attenuation, [tilted.lobe_mp_integral(p) for p in range(4)]))
if abs(f_integral - 1) < 0.1:
    sys.exit("failed: the 6-degree tilt at theta_o 60 should put eval's integral 10%% off 1, got %g" % f_integral)
if lobe_chi2(tilted, rng, 2) < 10:
    sys.exit("failed: the tilted TRT samples should not follow the eval lobe")
print("ok: untilted consistent; tilted 6 degrees at theta_o 60: int F = %.4f" % f_integral)
