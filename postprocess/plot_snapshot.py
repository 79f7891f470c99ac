#!/usr/bin/python3
"""The deformed assembly coloured by the volumetric strain J - 1 (the paper's Fig. 1), at the
first and the last equilibrium level. Reads snapshot_first.csv, snapshot_last.csv,
box_first.csv and box_last.csv of an isotropic_compression run.

usage: postprocess/plot_snapshot.py OUTPUT_DIRECTORY [--png FILE]
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import PolyCollection


def load(directory, which):
    cells = list(csv.DictReader(open(os.path.join(directory, f"snapshot_{which}.csv"))))
    box = next(csv.DictReader(open(os.path.join(directory, f"box_{which}.csv"))))
    polygons = [[(float(c[f"x{i}"]), float(c[f"y{i}"])) for i in range(8)] for c in cells]
    strain = np.array([float(c["J_minus_1"]) for c in cells])
    return polygons, strain, {k: float(v) for k, v in box.items()}, float(cells[0]["P_over_E"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory")
    parser.add_argument("--png", default=None)
    args = parser.parse_args()
    try:
        snapshots = [load(args.directory, which) for which in ("first", "last")]
    except (OSError, StopIteration, KeyError) as error:
        sys.exit(f"plot_snapshot: {error}")
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.2))
    for ax, (polygons, strain, box, P) in zip(axes, snapshots):
        # |J - 1| as intensity, as in the paper (compression is J < 1)
        collection = PolyCollection(polygons, array=np.abs(strain), cmap="viridis",
                                    edgecolors="face", linewidths=0.2)
        ax.add_collection(collection)
        ax.plot([box["x_min"], box["x_max"], box["x_max"], box["x_min"], box["x_min"]],
                [box["y_min"], box["y_min"], box["y_max"], box["y_max"], box["y_min"]], "k-")
        ax.set_xlim(box["x_min"] - 0.2, box["x_max"] + 0.2)
        ax.set_ylim(box["y_min"] - 0.2, box["y_max"] + 0.2)
        ax.set_aspect("equal")
        ax.set_title(f"P/E = {P:.3g}")
        fig.colorbar(collection, ax=ax, shrink=0.8, label="|J - 1| per cell")
    fig.tight_layout()
    out = args.png or os.path.join(args.directory, "snapshot.png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
