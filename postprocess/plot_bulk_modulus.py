#!/usr/bin/python3
"""The bulk modulus of compressed assemblies: the paper's Fig. 2 (K/E against phi for the
first run, with Eq. (k1) evaluated on the measured Z and Eq. (k2) with its fitted phi_max)
and, with several runs, Fig. 4 (K/E against phi for each friction coefficient, Eq. (k2)
fitted to each). Reads statistics.csv and summary.json of isotropic_compression runs.

usage: postprocess/plot_bulk_modulus.py RUN [RUN ...] [--png-prefix PREFIX]
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def k1(phi, Z, phi0, Z0):
    return Z * phi / (4 * math.pi) * (2.5 - phi0 / phi) - Z0 * phi / (8 * math.pi)


def k2(phi, b, phimax, phi0, Z0, k, alpha):
    return b * phi**2 / (2 * math.pi * (phimax - phi)) * (Z0 + k * np.maximum(phi - phi0, 0)**alpha)


def load(directory):
    rows = list(csv.DictReader(open(os.path.join(directory, "statistics.csv"))))
    summary = json.load(open(os.path.join(directory, "summary.json")))
    data = {key: np.array([float(r[key]) for r in rows]) for key in ("phi", "K_over_E", "Z", "P_over_E")}
    return data, summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--png-prefix", default=None)
    args = parser.parse_args()
    try:
        runs = [load(d) for d in args.runs]
    except (OSError, KeyError, ValueError) as error:
        sys.exit(f"plot_bulk_modulus: {error}")
    prefix = args.png_prefix or os.path.join(args.runs[0], "")

    # Fig. 2
    data, s = runs[0]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    keep = data["K_over_E"] > 0
    ax.plot(data["phi"][keep], data["K_over_E"][keep], "ko", label="softgrain, K = phi dP/dphi")
    ax.plot(data["phi"], k1(data["phi"], data["Z"], s["phi0"], s["Z0"]), "b--",
            label=f"Eq. (k1), measured Z ($R^2$ = {s['R2_k1']:.2f} for phi > {s['fit_above_phi']})")
    fine = np.linspace(s["phi0"], min(s["phi_max"] - 1e-3, data["phi"].max() + 0.005), 300)
    ax.plot(fine, k2(fine, s["b_used"], s["phi_max"], s["phi0"], s["Z0"], s["model_k"], s["model_alpha"]),
            "r-", label=f"Eq. (k2), b = {s['b_used']}, $\\phi_{{max}}$ = {s['phi_max']:.4f} "
                        f"($R^2$ = {s['R2_k2']:.2f})")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel(r"$K/E$")
    ax.set_title(f"N_p = {s['n_particles']}, mu = {s['friction']}: Z0 = {s['Z0']:.2f}, "
                 f"phi0 = {s['phi0']:.3f}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(prefix + "bulk_modulus.png", dpi=120)
    print(prefix + "bulk_modulus.png")

    # Fig. 4
    if len(runs) > 1:
        fig, ax = plt.subplots(figsize=(6, 4.5))
        for i, (data, s) in enumerate(runs):
            keep = data["K_over_E"] > 0
            colour = f"C{i}"
            ax.plot(data["phi"][keep], data["K_over_E"][keep], "o", color=colour, ms=4,
                    label=f"mu = {s['friction']}: phi0 = {s['phi0']:.3f}, Z0 = {s['Z0']:.2f}, "
                          f"phi_max = {s['phi_max']:.3f}")
            fine = np.linspace(s["phi0"], min(s["phi_max"] - 1e-3, data["phi"].max() + 0.005), 300)
            ax.plot(fine, k2(fine, s["b_used"], s["phi_max"], s["phi0"], s["Z0"], s["model_k"],
                             s["model_alpha"]), "--", color=colour)
        ax.set_yscale("log")
        ax.set_xlabel(r"$\phi$")
        ax.set_ylabel(r"$K/E$")
        ax.set_title("friction series, Eq. (k2) fitted to each (dashed)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6)
        fig.tight_layout()
        fig.savefig(prefix + "bulk_modulus_friction.png", dpi=120)
        print(prefix + "bulk_modulus_friction.png")


if __name__ == "__main__":
    main()
