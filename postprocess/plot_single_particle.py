#!/usr/bin/python3
"""The single-particle test (the paper's Fig. 3): P/E against phi_p at equilibrium with the
fitted law P/E = -b ln((phi_max - phi)/(phi_max - phi_0)), and deformed shapes at a few
levels. Reads statistics.csv, summary.json and shapes.csv of a single_particle run.

usage: postprocess/plot_single_particle.py OUTPUT_DIRECTORY [--png FILE]
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory")
    parser.add_argument("--png", default=None)
    args = parser.parse_args()
    try:
        rows = list(csv.DictReader(open(os.path.join(args.directory, "statistics.csv"))))
        summary = json.load(open(os.path.join(args.directory, "summary.json")))
        shapes = list(csv.DictReader(open(os.path.join(args.directory, "shapes.csv"))))
    except OSError as error:
        sys.exit(f"plot_single_particle: {error}")
    phi = np.array([float(r["phi"]) for r in rows])
    P = np.array([float(r["P_over_E"]) for r in rows])
    phi0, b, phimax = summary["phi_p0"], summary["b"], summary["phi_pmax"]

    fig, (ax, ax_shapes) = plt.subplots(1, 2, figsize=(10, 4.2),
                                        gridspec_kw={"width_ratios": [1.3, 1]})
    ax.plot(phi, P, "o", label="softgrain (equilibrium levels)")
    fine = np.linspace(phi0, min(phimax - 1e-4, phi.max() + 0.002), 300)
    ax.plot(fine, -b * np.log((phimax - fine) / (phimax - phi0)), "-",
            label=f"fit: b = {b:.3f} ± {summary['b_standard_error']:.3f}, "
                  f"$\\phi_{{max}}$ = {phimax:.4f}, $R^2$ = {summary['fit_R2']:.3f}")
    ax.set_xlabel(r"$\phi_p$")
    ax.set_ylabel(r"$P/E$")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"single particle, k = {summary['degree']}, refinement "
                 f"{summary['refinement']}, kappa/mu = {summary['kappa_over_mu']:.3g}")

    levels = sorted({int(float(s["level"])) for s in shapes})
    picks = [levels[0], levels[len(levels) // 2], levels[(3 * len(levels)) // 4], levels[-1]]
    for level, colour in zip(picks, ["C0", "C1", "C2", "C3"]):
        pts = np.array([(float(s["x"]), float(s["y"])) for s in shapes
                        if int(float(s["level"])) == level])
        pts = np.vstack([pts, pts[:1]])
        ax_shapes.plot(pts[:, 0], pts[:, 1], "-", color=colour,
                       label=f"P/E = {P[level - 1]:.3g}, $\\phi$ = {phi[level - 1]:.3f}")
    ax_shapes.set_aspect("equal")
    ax_shapes.set_title("deformed boundary")
    ax_shapes.legend(fontsize=7, loc="center")
    fig.tight_layout()
    out = args.png or os.path.join(args.directory, "single_particle.png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
