#!/usr/bin/python3
"""Error against run time from a refinement study's convergence.csv.

usage: postprocess/plot_convergence.py CONVERGENCE_CSV [--error error_quantity|error_L2|error_H1]
                                       [--output FILE.png] [--title TEXT]

One line per element degree, log-log: the chosen error against total_seconds.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("--error", default="error_quantity")
    parser.add_argument("--output", default=None)
    parser.add_argument("--title", default=None)
    args = parser.parse_args()

    with open(args.csv) as f:
        rows = list(csv.DictReader(f))
    if not rows or args.error not in rows[0]:
        sys.exit(f"plot_convergence: no column '{args.error}' in {args.csv}")
    by_degree = {}
    for row in rows:
        if row[args.error] == "":
            continue
        by_degree.setdefault(int(row["degree"]), []).append(
            (float(row["total_seconds"]), float(row[args.error]), int(row["dofs"])))
    if not by_degree:
        sys.exit(f"plot_convergence: column '{args.error}' is empty in {args.csv}")

    fig, ax = plt.subplots(figsize=(6, 4.5))
    for k in sorted(by_degree):
        pts = sorted(by_degree[k])
        ax.loglog([p[0] for p in pts], [max(p[1], 1e-16) for p in pts], "o-", label=f"Q{k}")
    ax.set_xlabel("run time [s]")
    ax.set_ylabel(args.error.replace("_", " "))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(title="degree")
    ax.set_title(args.title or args.csv)
    fig.tight_layout()
    output = args.output or args.csv.rsplit(".", 1)[0] + "_" + args.error + ".png"
    fig.savefig(output, dpi=120)
    print(output)


if __name__ == "__main__":
    main()
