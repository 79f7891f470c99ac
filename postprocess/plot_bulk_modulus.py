#!/usr/bin/python3
"""The bulk modulus of compressed assemblies: the paper's Fig. 2 (K/E against phi for the
first run, with Eq. (k1) evaluated on the measured Z and Eq. (k2) with its fitted phi_max),
the volumetric strain eps_v = ln(phi/phi0) against -4 (eps_l - eps_l at the first level)
(the paper: eps_v = 4 eps_l, eps_l = <ln(l/(r_i + r_j))> over the contacts) and, with several runs, Fig. 4 (K/E against phi for each friction coefficient, Eq. (k2)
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


def summary_from_statistics(data, friction, b=0.133, k=5.0, alpha=0.5, above=0.85):
    """What summary.json holds, for a run that was stopped before its last level (the
    scene writes statistics.csv after every level, summary.json only at the end): Z0 and
    phi0 from the first level, phi_max of Eq. (k2) by least squares on the relative
    residuals for phi > above (as analysis/bulk_modulus_models.cc), the R^2 of both."""
    from scipy.optimize import least_squares
    phi, K, Z = data["phi"], data["K_over_E"], data["Z"]
    phi0, Z0 = phi[0], Z[0]
    sel = (phi > above) & (K > 0)
    s = {"phi0": phi0, "Z0": Z0, "b_used": b, "model_k": k, "model_alpha": alpha,
         "fit_above_phi": above, "friction": friction, "n_particles": "?",
         "phi_max": float("nan"), "R2_k1": float("nan"), "R2_k2": float("nan")}
    if sel.sum() >= 2:
        top = phi[sel].max()
        fit = least_squares(lambda x: k2(phi[sel], b, max(x[0], top + 1e-9), phi0, Z0, k, alpha) / K[sel] - 1,
                            [min(1.0, top + 0.05)])
        s["phi_max"] = max(fit.x[0], top + 1e-9)
        def r2(model):
            return 1 - np.sum((K[sel] - model)**2) / np.sum((K[sel] - K[sel].mean())**2)
        s["R2_k1"] = r2(k1(phi[sel], Z[sel], phi0, Z0))
        s["R2_k2"] = r2(k2(phi[sel], b, s["phi_max"], phi0, Z0, k, alpha))
    return s


def load(directory):
    rows = list(csv.DictReader(open(os.path.join(directory, "statistics.csv"))))
    data = {key: np.array([float(r[key]) for r in rows]) for key in ("phi", "K_over_E", "Z", "P_over_E", "eps_v", "eps_l")}
    try:
        summary = json.load(open(os.path.join(directory, "summary.json")))
    except OSError:
        friction = float("nan")
        prm = os.path.join(directory, "parameters.prm")
        if os.path.exists(prm):  # written by softgrain at the start of a run
            section = []
            for line in open(prm):
                words = line.split()
                if words[:1] == ["subsection"]:
                    section.append(" ".join(words[1:]))
                elif words[:1] == ["end"] and section:
                    section.pop()
                elif section[-1:] == ["Body contact"] and line.strip().startswith("set Friction coefficient"):
                    friction = float(line.split("=")[1])
        elif os.path.exists(os.path.join(directory, "friction.txt")):
            friction = float(open(os.path.join(directory, "friction.txt")).read())
        summary = summary_from_statistics(data, friction)
        summary["partial"] = True
        sample = os.path.join(directory, "sample.csv")
        if os.path.exists(sample):
            summary["n_particles"] = sum(1 for _ in open(sample)) - 1
        print(f"{directory}: no summary.json (run stopped at P/E = {data['P_over_E'][-1]:.3g}); "
              f"fitted here: phi0 = {summary['phi0']:.4f}, Z0 = {summary['Z0']:.3f}, "
              f"phi_max = {summary['phi_max']:.4f}, R2 (k1) = {summary['R2_k1']:.3f}, "
              f"R2 (k2) = {summary['R2_k2']:.3f}")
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

    # eps_v against 4 eps_l, eps_l taken from its first level: at P -> 0 the contacts sit
    # on chords of the 16-node boundary polygons, l < r_i + r_j by a geometric offset
    fig, ax = plt.subplots(figsize=(4.5, 4.5))
    top = 0
    for i, (d, s_) in enumerate(runs):
        shift = -4 * (d["eps_l"] - d["eps_l"][0])
        top = max(top, shift.max(), d["eps_v"].max())
        ax.plot(shift, d["eps_v"], "o-", color=f"C{i}", ms=3,
                label=f"mu = {s_['friction']} (eps_l at the first level {d['eps_l'][0]:.4f})")
    ax.plot([0, top], [0, top], "k:", label=r"$\varepsilon_v = 4 |\Delta\varepsilon_\ell|$")
    ax.set_xlabel(r"$-4 (\varepsilon_\ell - \varepsilon_{\ell,0})$, "
                  r"$\varepsilon_\ell = \langle \ln(\ell / (r_i + r_j)) \rangle$")
    ax.set_ylabel(r"$\varepsilon_v = \ln(\phi / \phi_0)$")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(prefix + "strains.png", dpi=120)
    print(prefix + "strains.png")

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
