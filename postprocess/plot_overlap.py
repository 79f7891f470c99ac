#!/usr/bin/python3
"""Where the bodies of an isotropic_compression run overlap on their curved boundaries, at
the first or the last equilibrium level: the pairs whose outlines cross, the worst pairs
drawn close up with their boundary nodes, the overlap shaded.

Reads snapshot_first.csv / snapshot_last.csv (each cell's 8 points, at 0, 1/2 and 1 of
its edges). Each body's boundary is the chain of the cell edges that no other cell of
the body shares, each edge the quadratic through its three points: the body's own
curve for Q2, an approximation of it for other degrees. The overlap areas are estimated
on a raster of the pair's common box (--raster points a side); the run's own measure is
statistics.csv's max_overlap_over_area (analysis/body_overlap, clipping in C++).

usage: postprocess/plot_overlap.py OUTPUT_DIRECTORY [--level first|last] [--pairs 2]
                                   [--raster 400] [--png FILE]
"""
import argparse
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.path import Path

SAMPLES_PER_EDGE = 64


def load_cells(directory, which):
    """body -> list of cells, each an (8, 2) array of the points around it"""
    bodies = defaultdict(list)
    with open(os.path.join(directory, f"snapshot_{which}.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"snapshot_{which}.csv has no cells")
    for row in rows:
        points = np.array([[float(row[f"x{i}"]), float(row[f"y{i}"])] for i in range(8)])
        bodies[int(row["body"])].append(points)
    return bodies, float(rows[0]["P_over_E"])


def outline(cells):
    """The boundary of one body: sampled quadratic edges chained counter-clockwise, and
    the boundary nodes (edge ends and midpoints)."""
    def key(p):
        return (round(p[0], 9), round(p[1], 9))

    edges = []  # (start, mid, end) of every cell edge, counter-clockwise in its cell
    for c in cells:
        for e in range(4):
            edges.append((c[2 * e], c[2 * e + 1], c[(2 * e + 2) % 8]))
    count = defaultdict(int)
    for a, _, b in edges:
        count[frozenset((key(a), key(b)))] += 1
    boundary = {key(a): (a, m, b) for a, m, b in edges if count[frozenset((key(a), key(b)))] == 1}
    if not boundary:
        raise ValueError("a body without boundary edges")
    start = next(iter(boundary))
    t = np.linspace(0, 1, SAMPLES_PER_EDGE, endpoint=False)[:, None]
    # the quadratic through the points at 0, 1/2, 1
    shape = [(1 - t) * (1 - 2 * t), 4 * t * (1 - t), t * (2 * t - 1)]
    curve, nodes, k = [], [], start
    for _ in range(len(boundary)):
        a, m, b = boundary[k]
        curve.append(shape[0] * a + shape[1] * m + shape[2] * b)
        nodes += [a, m]
        k = key(b)
        if k == start:
            break
    else:
        raise ValueError("the boundary edges do not close into one curve")
    return np.vstack(curve), np.array(nodes)


def overlaps(curves, raster):
    """(area over the smaller body's, a, b, inside mask, grid) of every pair whose sampled outlines overlap"""
    paths = [Path(c) for c in curves]
    lows = [c.min(axis=0) for c in curves]
    highs = [c.max(axis=0) for c in curves]
    found = []
    for a in range(len(curves)):
        for b in range(a + 1, len(curves)):
            low, high = np.maximum(lows[a], lows[b]), np.minimum(highs[a], highs[b])
            if np.any(high <= low):
                continue
            x = np.linspace(low[0], high[0], raster)
            y = np.linspace(low[1], high[1], raster)
            X, Y = np.meshgrid(x, y)
            points = np.column_stack([X.ravel(), Y.ravel()])
            inside = paths[a].contains_points(points) & paths[b].contains_points(points)
            if inside.any():
                cell = (x[1] - x[0]) * (y[1] - y[0])
                area = inside.sum() * cell
                fraction = area / min(polygon_area(curves[a]), polygon_area(curves[b]))
                found.append((fraction, a, b, inside, points))
    return sorted(found, key=lambda o: -o[0])


def polygon_area(c):
    return 0.5 * abs(np.dot(c[:, 0], np.roll(c[:, 1], -1)) - np.dot(c[:, 1], np.roll(c[:, 0], -1)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory")
    parser.add_argument("--level", choices=("first", "last"), default="last")
    parser.add_argument("--pairs", type=int, default=2, help="worst pairs drawn (1-6)")
    parser.add_argument("--raster", type=int, default=400, help="raster points a side (50-4000)")
    parser.add_argument("--png", default=None)
    args = parser.parse_args()
    if not 1 <= args.pairs <= 6 or not 50 <= args.raster <= 4000:
        sys.exit("plot_overlap: --pairs must be in 1..6 and --raster in 50..4000")
    try:
        cells, P = load_cells(args.directory, args.level)
        bodies = sorted(cells)
        shapes = [outline(cells[b]) for b in bodies]
    except (OSError, KeyError, ValueError) as error:
        sys.exit(f"plot_overlap: {error}")
    curves = [s[0] for s in shapes]
    found = overlaps(curves, args.raster)
    print(f"P/E = {P:.3g}: {len(found)} overlapping pairs")
    for fraction, a, b, _, _ in found[:10]:
        print(f"  bodies {bodies[a]} and {bodies[b]}: overlap {fraction:.2e} of the smaller's area")
    if not found:
        return
    shown = found[: args.pairs]
    fig, axes = plt.subplots(1, len(shown), figsize=(5.5 * len(shown), 5.5), squeeze=False)
    for ax, (fraction, a, b, inside, points) in zip(axes[0], shown):
        for body, colour in ((a, "C0"), (b, "C1")):
            c, nodes = shapes[body]
            closed = np.vstack([c, c[:1]])
            ax.plot(closed[:, 0], closed[:, 1], colour, lw=1)
            ax.plot(nodes[:, 0], nodes[:, 1], "o", color=colour, ms=3)
        ax.plot(points[inside, 0], points[inside, 1], ",", color="C3")
        low, high = points[inside].min(axis=0), points[inside].max(axis=0)
        margin = 0.3 * max(high - low)
        ax.set_xlim(low[0] - margin, high[0] + margin)
        ax.set_ylim(low[1] - margin, high[1] + margin)
        ax.set_aspect("equal")
        ax.set_title(f"bodies {bodies[a]}, {bodies[b]}: overlap {fraction:.1e}")
    fig.suptitle(f"P/E = {P:.3g}: boundary curves, nodes, and their overlap (red)")
    fig.tight_layout()
    out = args.png or os.path.join(args.directory, f"overlap_{args.level}.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
