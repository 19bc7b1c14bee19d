#!/usr/bin/env python3
"""Is Cycles 3.4's Principled Hair (Chiang) BSDF sampled with the density it reports?

    tools/cycles_hair_sampling_check.py [--samples N] [--seed S] [--hairvk build/hairvk]

For white hair (sigma_a 0; Blender roughness and radial roughness 0.3, IOR
1.55; offsets 0, 2 and 6 degrees with no coat, and coat 0.5 with offset 0),
several theta_o and h, this prints:

- the integral over the sphere of Cycles' eval F (its f times cos theta_i,
  the value next-event estimation multiplies light by), lobe by lobe and in
  all, by quadrature (1 for an energy-conserving white fibre);
- the integral of the pdf Cycles reports (F's lobes weighted by the
  luminance shares), which a density must make 1;
- a Monte-Carlo estimate of E[F / pdf] under Cycles' sampling procedure
  (what a BSDF-sampled path carries), and of the sampled density against
  the reported pdf, per lobe, in sin(theta_i) bins (chi-square);
- with --hairvk, the same integrals of hairvk's f |cos theta_i| and pdf, from
  `hairvk bsdf` on a grid of directions.

The Cycles formulas are those of intern/cycles/kernel/closure/bsdf_hair_principled.h
in Blender 3.4 (Chiang et al. 2016, d'Eon et al. 2011 for the longitudinal
lobe and its sampling), written anew here: Mp, the trimmed logistic Np,
the lobes' tilt by rotating theta_i (+2 alpha for R, -alpha for TT,
-4 alpha for TRT, the residual untilted), sampling sin theta_i about
-theta_o with the lobe's variance (lobe R with the uncoated one) and then
rotating it by the opposite tilt, and reporting the luminance-weighted F as
the pdf. Mp is evaluated in double with an exact I0 (Cycles' float series
is cut after ten terms; that is a separate, smaller effect: docs/materials.md).
"""

import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LOBES = ("R", "TT", "TRT", "TRRT+")


def variance_from_roughness(b):
    return (0.726 * b + 0.812 * b ** 2 + 3.7 * b ** 20) ** 2


def logistic_scale_from_roughness(b):
    return (0.265 * b + 1.194 * b ** 2 + 5.372 * b ** 22) * math.sqrt(math.pi / 8)


def longitudinal(sin_i, cos_i, sin_o, cos_o, v):
    """d'Eon's Mp, normalised over sin(theta_i) (so over solid angle with Np)."""
    return np.exp(-sin_i * sin_o / v) * np.i0(cos_i * cos_o / v) / (2 * v * math.sinh(1 / v))


def trimmed_logistic(x, s):
    cdf_minus_pi = 1 / (1 + math.exp(math.pi / s))
    e = np.exp(-np.abs(x) / s)
    return e / (s * (1 + e) ** 2) / (1 - 2 * cdf_minus_pi)


def sample_trimmed_logistic(u, s):
    cdf_minus_pi = 1 / (1 + math.exp(math.pi / s))
    return np.clip(-s * np.log(1 / (u * (1 - 2 * cdf_minus_pi) + cdf_minus_pi) - 1), -math.pi, math.pi)


def wrap(a):
    return (a + math.pi) - 2 * math.pi * np.floor((a + math.pi) / (2 * math.pi)) - math.pi


def fresnel(cos_i, eta):
    sin_t2 = (1 - cos_i ** 2) / eta ** 2
    if sin_t2 >= 1:
        return 1.0
    cos_t = math.sqrt(1 - sin_t2)
    rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    return 0.5 * (rs ** 2 + rp ** 2)


def rotate(sin_t, cos_t, angle):
    """sin and |cos| of theta + angle, as Cycles' hair_alpha_angles folds them."""
    return sin_t * math.cos(angle) + cos_t * math.sin(angle), np.abs(cos_t * math.cos(angle) - sin_t * math.sin(angle))


class CyclesWhiteHair:
    """Cycles' Principled Hair closure for sigma_a 0 at one (theta_o, h)."""

    def __init__(self, theta_o, h, offset, roughness=0.3, radial_roughness=0.3, eta=1.55, coat=0.0):
        self.sin_o, self.cos_o = math.sin(theta_o), math.cos(theta_o)
        self.v = variance_from_roughness(roughness)
        self.v_r = variance_from_roughness(max(min((1 - coat) * roughness, 1), 0.001))
        self.s = logistic_scale_from_roughness(radial_roughness)
        self.alpha = offset
        self.gamma_o = math.asin(h)
        sin_gamma_t = h * self.cos_o / math.sqrt(eta ** 2 - self.sin_o ** 2)
        self.gamma_t = math.asin(sin_gamma_t)
        f = fresnel(self.cos_o * math.cos(self.gamma_o), eta)
        t = 1.0  # white: no absorption
        a = [f, (1 - f) ** 2 * t]
        a.append(a[1] * t * f)
        a.append(a[2] * t * f / (1 - t * f))
        self.attenuation = np.array(a)
        self.energy = self.attenuation / self.attenuation.sum()  # grey: the luminance shares
        # Each tilted lobe's rotation of theta_i in eval, and its variance there.
        self.eval_rotation = [2 * offset, -offset, -4 * offset, 0.0]
        self.eval_variance = [self.v_r, self.v / 4, 4 * self.v, 4 * self.v]
        self.sample_variance = [self.v, self.v / 4, 4 * self.v, 4 * self.v]

    def delta_phi(self, p):
        return 2 * p * self.gamma_t - 2 * self.gamma_o + p * math.pi

    def lobe_mp(self, p, sin_i, cos_i):
        s, c = rotate(sin_i, cos_i, self.eval_rotation[p])
        return longitudinal(s, c, self.sin_o, self.cos_o, self.eval_variance[p])

    def lobe_np(self, p, phi):
        if p == 3:
            return np.full_like(phi, 1 / (2 * math.pi))
        return trimmed_logistic(wrap(phi - self.delta_phi(p)), self.s)

    def eval_and_pdf(self, sin_i, cos_i, phi):
        f = np.zeros_like(sin_i)
        pdf = np.zeros_like(sin_i)
        for p in range(4):
            lobe = self.lobe_mp(p, sin_i, cos_i) * self.lobe_np(p, phi)
            f += self.attenuation[p] * lobe
            pdf += self.energy[p] * lobe
        return f, pdf

    def lobe_mp_integral(self, p, n=20000):
        """Integral over sin(theta_i) of the lobe's Mp as eval has it (midpoint rule in theta)."""
        theta = (np.arange(n) + 0.5) / n * math.pi - math.pi / 2
        return float(np.sum(self.lobe_mp(p, np.sin(theta), np.cos(theta)) * np.cos(theta)) * math.pi / n)

    def sample(self, rng, n):
        """Cycles' bsdf_principled_hair_sample: (lobe, sin theta_i, cos theta_i, phi)."""
        u_lobe, u_theta, u_phi = rng.random(n), rng.random(n), rng.random(n)
        cumulative = np.cumsum(self.energy)
        lobe = np.minimum(np.searchsorted(cumulative, u_lobe, side="right"), 3)
        v = np.array(self.sample_variance)[lobe]
        u = np.maximum(rng.random(n), 1e-5)
        fac = 1 + v * np.log(u + (1 - u) * np.exp(-2 / v))
        sin_i = -fac * self.sin_o + np.sqrt(np.maximum(1 - fac ** 2, 0)) * np.cos(2 * math.pi * u_theta) * self.cos_o
        cos_i = np.sqrt(np.maximum(1 - sin_i ** 2, 0))
        for p in range(3):
            chosen = lobe == p
            # The sample is taken about the untilted axis, then rotated by the opposite of eval's tilt.
            sin_i[chosen], cos_i[chosen] = rotate(sin_i[chosen], cos_i[chosen], -self.eval_rotation[p])
        phi = np.where(lobe < 3, np.array([self.delta_phi(p) for p in range(4)])[lobe] + sample_trimmed_logistic(u_phi, self.s),
                       2 * math.pi * u_phi)
        return lobe, sin_i, cos_i, phi


def cycles_rows(args):
    rng = np.random.default_rng(args.seed)
    bins = np.linspace(-1, 1, 41)
    print("## Cycles 3.4, white hair (sigma_a 0), roughness 0.3 / 0.3, IOR 1.55")
    print()
    print("int F: the integral of eval's F over the sphere (1 conserves energy); int pdf: of the reported pdf "
          "(a density gives 1); E[F/pdf]: the mean weight of a BSDF-sampled direction (%d samples, seed %d); "
          "chi2/dof: the sampled sin(theta_i) of each lobe against the lobe's eval Mp normalised, 40 bins "
          "(about 1 if the reported lobe is the sampled one; 1.6 is the 1%% point and 1.8 the 0.1%% point for 40 dof)." % (args.samples, args.seed))
    print()
    print("| offset | coat | theta_o | h | int Mp R / TT / TRT / TRRT+ | int F | int pdf | E[F/pdf] | chi2/dof R / TT / TRT |")
    print("|---|---|---|---|---|---|---|---|---|")
    for offset_deg, coat in ((0, 0), (2, 0), (6, 0), (0, 0.5)):
        for theta_o_deg in (-60, -30, 0, 30, 60):
            for h in (0.0, 0.5, 0.9):
                bsdf = CyclesWhiteHair(math.radians(theta_o_deg), h, math.radians(offset_deg), coat=coat)
                mp_integrals = [bsdf.lobe_mp_integral(p) for p in range(4)]
                # Np integrates to 1 over phi for every lobe, so F's integral is the Ap-weighted Mp integrals.
                f_integral = float(np.dot(bsdf.attenuation, mp_integrals))
                pdf_integral = float(np.dot(bsdf.energy, mp_integrals))
                lobe, sin_i, cos_i, phi = bsdf.sample(rng, args.samples)
                f, pdf = bsdf.eval_and_pdf(sin_i, cos_i, phi)
                weight = float(np.mean(f / pdf))
                chi2 = []
                for p in range(3):
                    chosen = sin_i[lobe == p]
                    observed, _ = np.histogram(chosen, bins)
                    # The eval lobe's Mp, normalised, integrated over each sin(theta_i) bin.
                    fine = np.linspace(-1, 1, 40 * 400 + 1)
                    centres = 0.5 * (fine[1:] + fine[:-1])
                    density = bsdf.lobe_mp(p, centres, np.sqrt(1 - centres ** 2)) * (fine[1] - fine[0])
                    expected = density.reshape(40, 400).sum(axis=1)
                    expected *= len(chosen) / expected.sum()
                    used = expected > 5
                    chi2.append(float(np.sum((observed[used] - expected[used]) ** 2 / expected[used]) / max(used.sum() - 1, 1)))
                print("| %g | %g | %d | %.1f | %s | %.4f | %.4f | %.4f | %s |" % (
                    offset_deg, coat, theta_o_deg, h, " / ".join("%.4f" % m for m in mp_integrals), f_integral, pdf_integral,
                    weight, " / ".join("%.1f" % c for c in chi2)), flush=True)


def hairvk_rows(args):
    """hairvk's f |cos theta_i| and pdf integrated over a (theta_i, phi) grid from `hairvk bsdf`."""
    n_theta, n_phi = 360, 360
    theta = (np.arange(n_theta) + 0.5) / n_theta * math.pi - math.pi / 2
    phi = (np.arange(n_phi) + 0.5) / n_phi * 2 * math.pi - math.pi
    tt, pp = np.meshgrid(theta, phi, indexing="ij")
    # Fibre frame of `hairvk bsdf`: +x along the tangent, so sin(theta) is the x component.
    wi = np.stack([np.sin(tt), np.cos(tt) * np.cos(pp), np.cos(tt) * np.sin(pp)], axis=-1).reshape(-1, 3)
    cell = (math.pi / n_theta) * (2 * math.pi / n_phi) * np.cos(tt).reshape(-1)
    print()
    print("## hairvk (`hairvk bsdf --precision double`), white hair, beta_m 0.3, beta_n 0.3, eta 1.55, alpha = -offset")
    print()
    print("Integrals over a %d x %d (theta_i, phi) midpoint grid: int f|cos| (1 conserves energy), int pdf (1 for a density)." % (n_theta, n_phi))
    print()
    print("| offset | theta_o | h | int f cos R, G, B | int pdf |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for offset_deg in (0, 2, 6):
            for theta_o_deg in (-60, 0, 60):
                for h in (0.5,):
                    t = math.radians(theta_o_deg)
                    query, result = os.path.join(tmp, "q.csv"), os.path.join(tmp, "r.csv")
                    with open(query, "w", newline="") as out:
                        w = csv.writer(out)
                        w.writerow(["h", "beta_m", "beta_n", "alpha_deg", "eta", "wo_x", "wo_y", "wo_z", "wi_x", "wi_y", "wi_z",
                                    "sigma_a_r", "sigma_a_g", "sigma_a_b"])
                        wo = (math.sin(t), math.cos(t), 0.0)
                        for d in wi:
                            w.writerow([h, 0.3, 0.3, -offset_deg, 1.55, *wo, *d, 0, 0, 0])
                    run = subprocess.run([args.hairvk, "bsdf", "--in", query, "--out", result, "--precision", "double"],
                                         capture_output=True, text=True)
                    if run.returncode != 0:
                        sys.exit("cycles_hair_sampling_check.py: hairvk bsdf failed (exit %d): %s" % (run.returncode, run.stderr))
                    with open(result) as f:
                        rows = list(csv.DictReader(f))
                    pdf = float(np.sum(np.array([float(r["pdf"]) for r in rows]) * cell))
                    # f as pbrt-v3 has it: the integrator multiplies by |cos| of wi to the shading normal z,
                    # so the hemisphere measure's cosine is that one, not theta_i's.
                    cos_z = np.abs(wi[:, 2])
                    fcos = [float(np.sum(np.array([float(r["f_" + c]) for r in rows]) * cos_z * cell)) for c in "rgb"]
                    print("| %g | %d | %.1f | %s | %.4f |" % (offset_deg, theta_o_deg, h, ", ".join("%.4f" % x for x in fcos), pdf),
                          flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--samples", type=int, default=400000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--hairvk", help="also integrate hairvk's f and pdf with this binary's `bsdf` command")
    args = parser.parse_args()
    if args.samples < 1000:
        sys.exit("cycles_hair_sampling_check.py: --samples must be at least 1000, got %d" % args.samples)
    cycles_rows(args)
    if args.hairvk:
        hairvk_rows(args)


if __name__ == "__main__":
    main()
