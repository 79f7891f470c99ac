#!/usr/bin/python3
"""One markdown table row per isotropic_compression run: levels done (and the last P/E),
phi0 (polygons / FE areas), Z0, Z at the last level, phi_max of Eq. (k2) and R^2 of
Eq. (k1) and (k2) above phi = 0.85 (from summary.json, or fitted from statistics.csv for a
run stopped early, as postprocess/plot_bulk_modulus.py does), the largest
|P_granular - P| / P, penetration / d_min and area change, steps and run time.

usage: postprocess/summarise_runs.py RUN [RUN ...]
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_bulk_modulus import load  # noqa: E402


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print("| run | mu | levels (last P/E) | phi0 (polygon / FE) | Z0 | Z last | phi_max (k2) | "
          "R^2 (k1) | R^2 (k2) | max abs(P_gran - P)/P | max penetration / d_min | "
          "max area change | steps | seconds |")
    print("|---" * 14 + "|")
    for run in sys.argv[1:]:
        try:
            rows = list(csv.DictReader(open(os.path.join(run, "statistics.csv"))))
            _, s = load(run)
        except (OSError, KeyError, ValueError) as error:
            sys.exit(f"summarise_runs: {run}: {error}")
        col = lambda key: [float(r[key]) for r in rows]
        P, Pg = col("P_over_E"), col("P_over_E_granular")
        mismatch = max(abs(g - p) / p for g, p in zip(Pg, P))
        partial = " (stopped)" if s.get("partial") else ""
        print(f"| {os.path.basename(os.path.normpath(run))}{partial} | {s['friction']} | "
              f"{len(rows)} ({P[-1]:.3g}) | {s['phi0']:.4f} / {col('phi_fe')[0]:.4f} | "
              f"{s['Z0']:.2f} | {col('Z')[-1]:.2f} | {s['phi_max']:.4f} | {s['R2_k1']:.2f} | "
              f"{s['R2_k2']:.2f} | {mismatch:.1e} | {max(col('max_penetration')):.1e} | "
              f"{max(col('area_change')):.1e} | {int(sum(col('steps')))} | "
              f"{sum(col('seconds')):.0f} |")


if __name__ == "__main__":
    main()
