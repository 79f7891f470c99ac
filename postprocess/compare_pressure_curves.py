#!/usr/bin/python3
"""How far apart two single-particle runs under pressure control are: P/E of each level of
the first run against the second run's P/E at the same phi (the second's log P
interpolated quadratically in phi, both curves rising), over a phi range; and their
fits b and phi_pmax (summary.json). For mesh convergence, give the coarser run first.

usage: postprocess/compare_pressure_curves.py RUN_A RUN_B [--phi-min 0.80]
       [--phi-max 0.985] [--tolerance T] [--fit-tolerance F]
With --tolerance, the exit status is 1 when the largest relative difference of P exceeds T,
or (with --fit-tolerance) when b or phi_pmax differ by more than F relative (a check for
scripts and tests), 0 otherwise.
"""
import argparse
import csv
import json
import math
import os
import sys


def load(run):
    try:
        rows = list(csv.DictReader(open(os.path.join(run, "statistics.csv"))))
        summary = json.load(open(os.path.join(run, "summary.json")))
        curve = [(float(r["phi"]), float(r["P_over_E"])) for r in rows]
    except (OSError, KeyError, ValueError) as error:
        sys.exit(f"compare_pressure_curves: {run}: {error}")
    if any(b[0] <= a[0] or b[1] <= a[1] for a, b in zip(curve, curve[1:])):
        sys.exit(f"compare_pressure_curves: {run}: phi and P/E do not both rise level by level")
    return curve, summary


def at_phi(curve, phi):
    """P/E of the curve at phi: log P quadratic in phi through the three levels around
    the nearest one (at the same applied P the two runs' phi differ by far less than a
    level's step, so this is the curve's value to second order; linear interpolation
    over a step would itself be off by ~1 % near phi = 0.80); None outside the curve"""
    phis = [p for p, _ in curve]
    if len(curve) < 3 or not phis[0] <= phi <= phis[-1]:
        return None
    j = min(range(len(phis)), key=lambda i: abs(phis[i] - phi))
    j = min(max(j, 1), len(curve) - 2)
    value = 0.0
    for i in (j - 1, j, j + 1):
        weight = 1.0
        for m in (j - 1, j, j + 1):
            if m != i:
                weight *= (phi - phis[m]) / (phis[i] - phis[m])
        value += weight * math.log(curve[i][1])
    return math.exp(value)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_a")
    parser.add_argument("run_b")
    parser.add_argument("--phi-min", type=float, default=0.80)
    parser.add_argument("--phi-max", type=float, default=0.985)
    parser.add_argument("--tolerance", type=float)
    parser.add_argument("--fit-tolerance", type=float)
    args = parser.parse_args()
    a, sa = load(args.run_a)
    b, sb = load(args.run_b)
    print("phi,P_over_E_a,P_over_E_b,relative_difference")
    worst, worst_phi, compared = 0.0, None, 0
    for phi, P in a:
        if not args.phi_min <= phi <= args.phi_max:
            continue
        Pb = at_phi(b, phi)
        if Pb is None:
            continue
        d = P / Pb - 1
        compared += 1
        print(f"{phi:.6f},{P:.6e},{Pb:.6e},{d:+.3e}")
        if abs(d) >= abs(worst):
            worst, worst_phi = d, phi
    if compared == 0:
        sys.exit("compare_pressure_curves: no level of the first run lies in the phi range "
                 "of the second")
    print(f"# levels compared over phi in [{args.phi_min}, {args.phi_max}]: {compared}; "
          f"largest difference {worst:+.3e} at phi = {worst_phi:.4f}")
    fits_apart = False
    for key in ("b", "phi_pmax"):
        if key in sa and key in sb:
            difference = sa[key] / sb[key] - 1
            print(f"# {key}: {sa[key]:.5f} / {sb[key]:.5f} "
                  f"(relative difference {difference:+.2e})")
            fits_apart |= args.fit_tolerance is not None and abs(difference) > args.fit_tolerance
        elif args.fit_tolerance is not None:
            sys.exit(f"compare_pressure_curves: no {key} in both summaries")
    print(f"# seconds: {sa.get('total_seconds', float('nan')):.1f} / "
          f"{sb.get('total_seconds', float('nan')):.1f}")
    if (args.tolerance is not None and abs(worst) > args.tolerance) or fits_apart:
        sys.exit(1)


if __name__ == "__main__":
    main()
