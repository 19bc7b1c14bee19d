#!/usr/bin/python3
"""Plots the hair BSDF's lobes with `hairvk bsdf`.

Left: f |wi.z| over the sphere of wi (x = phi_i - phi_o, y = theta_i) for
one wo. Right: slices through it, along theta_i at the azimuths of the R,
TT and TRT peaks, and along phi at theta_i = -theta_o.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLUMNS = ["h", "beta_m", "beta_n", "alpha_deg", "eta", "sigma_a_r", "sigma_a_g", "sigma_a_b",
           "wo_x", "wo_y", "wo_z", "wi_x", "wi_y", "wi_z"]


def direction(theta, phi):
    return (math.sin(theta), math.cos(theta) * math.cos(phi), math.cos(theta) * math.sin(phi))


def evaluate(args, directions):
    wo = direction(math.radians(args.theta_o), 0.0)
    with tempfile.TemporaryDirectory() as tmp:
        query, result = os.path.join(tmp, "q.csv"), os.path.join(tmp, "r.csv")
        with open(query, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(COLUMNS)
            for wi in directions:
                w.writerow([args.h, args.beta_m, args.beta_n, args.alpha, args.eta, *args.sigma_a, *wo, *wi])
        subprocess.run([args.hairvk, "bsdf", "--in", query, "--out", result, "--device", args.device], check=True)
        with open(result) as f:
            rows = list(csv.DictReader(f))
    # f |wi.z|, luminance-weighted like the lobe choice.
    return np.array([(0.2127 * float(r["f_r"]) + 0.7152 * float(r["f_g"]) + 0.0722 * float(r["f_b"]))
                     * abs(float(r["wi_z"])) for r in rows])


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--hairvk", default="build/hairvk")
    p.add_argument("--out", default="lobes.png")
    p.add_argument("--device", default="cpu")
    p.add_argument("--theta-o", type=float, default=30.0, help="degrees")
    p.add_argument("--h", type=float, default=0.3)
    p.add_argument("--beta-m", type=float, default=0.3)
    p.add_argument("--beta-n", type=float, default=0.3)
    p.add_argument("--alpha", type=float, default=2.0, help="degrees")
    p.add_argument("--eta", type=float, default=1.55)
    p.add_argument("--sigma-a", type=float, nargs=3, default=[0.06, 0.10, 0.20])
    p.add_argument("--resolution", type=int, default=180)
    args = p.parse_args()

    n = args.resolution
    thetas = np.linspace(-math.pi / 2, math.pi / 2, n)
    phis = np.linspace(-math.pi, math.pi, 2 * n)
    grid = [direction(t, ph) for t in thetas for ph in phis]
    theta_slice = np.linspace(-math.pi / 2, math.pi / 2, 400)
    phi_slice = np.linspace(-math.pi, math.pi, 800)
    theta_i = -math.radians(args.theta_o)
    slices = [direction(theta_i, ph) for ph in phi_slice]
    # Peaks of R, TT, TRT at phi = 2p gamma_t - 2 gamma_o + p pi (gamma_t ~ asin(h / eta)).
    gamma_o, gamma_t = math.asin(args.h), math.asin(args.h / args.eta)
    peak_phis = [2 * p * gamma_t - 2 * gamma_o + p * math.pi for p in range(3)]
    for ph in peak_phis:
        slices += [direction(t, ph) for t in theta_slice]

    values = evaluate(args, grid + slices)
    image = values[: len(grid)].reshape(n, 2 * n)
    rest = values[len(grid):]
    along_phi = rest[: len(phi_slice)]
    along_theta = rest[len(phi_slice):].reshape(3, len(theta_slice))

    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    im = axes[0].imshow(np.log10(image + 1e-6), origin="lower", aspect="auto", cmap="magma",
                        extent=[-180, 180, -90, 90])
    axes[0].set_xlabel("phi_i - phi_o (deg)")
    axes[0].set_ylabel("theta_i (deg)")
    axes[0].set_title("log10 f |cos| over the sphere")
    fig.colorbar(im, ax=axes[0])
    axes[1].plot(np.degrees(phi_slice), along_phi)
    axes[1].set_xlabel("phi_i - phi_o (deg)")
    axes[1].set_title(f"f |cos| at theta_i = {-args.theta_o:.0f} deg")
    for p, name in enumerate(["R", "TT", "TRT"]):
        axes[2].plot(np.degrees(theta_slice), along_theta[p], label=f"phi at {name} peak")
    axes[2].set_xlabel("theta_i (deg)")
    axes[2].set_title("f |cos| along theta_i")
    axes[2].legend()
    fig.suptitle(f"hair BSDF: theta_o {args.theta_o} deg, h {args.h}, beta_m {args.beta_m}, beta_n {args.beta_n}, "
                 f"alpha {args.alpha} deg, eta {args.eta}, sigma_a {args.sigma_a}")
    fig.tight_layout()
    fig.savefig(args.out, dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main())
