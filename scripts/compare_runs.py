#!/usr/bin/env python3
"""Compares the results of two softgrain runs, file by file, without the timings.

    scripts/compare_runs.py OLD_OUTPUT_DIR NEW_OUTPUT_DIR

For every CSV file both folders hold (statistics.csv, shapes.csv, ...), the columns
whose name contains "seconds" are dropped and the rest compared cell by cell as text
(so "identical" means the same digits); summary.json is compared key by key without
the keys that contain "seconds". Prints one line per file and exits with status 1 if
any differs.
"""
import csv
import json
import pathlib
import sys


def table_without_times(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return [], []
    keep = [i for i, name in enumerate(rows[0]) if "seconds" not in name]
    return [rows[0][i] for i in keep], [[r[i] for i in keep if i < len(r)] for r in rows[1:]]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    old, new = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    different = 0
    for old_file in sorted(old.glob("*.csv")):
        new_file = new / old_file.name
        if not new_file.exists():
            continue
        old_header, old_rows = table_without_times(old_file)
        new_header, new_rows = table_without_times(new_file)
        if old_header != new_header:
            print(f"{old_file.name}: columns differ: {set(old_header) ^ set(new_header)}")
            different += 1
            continue
        cells = sum(len(r) for r in old_rows)
        mismatches = [(i, old_header[j], a, b)
                      for i, (ra, rb) in enumerate(zip(old_rows, new_rows))
                      for j, (a, b) in enumerate(zip(ra, rb)) if a != b]
        if len(old_rows) != len(new_rows) or mismatches:
            different += 1
            print(f"{old_file.name}: {len(old_rows)} against {len(new_rows)} rows, "
                  f"{len(mismatches)} cells differ; first: {mismatches[:3]}")
        else:
            print(f"{old_file.name}: identical ({len(old_rows)} rows, {len(old_header)} "
                  f"columns, {cells} cells; timing columns left out)")
    if (old / "summary.json").exists() and (new / "summary.json").exists():
        a, b = (json.load(open(p / "summary.json")) for p in (old, new))
        a = {k: v for k, v in a.items() if "seconds" not in k}
        b = {k: v for k, v in b.items() if "seconds" not in k}
        if a == b:
            print(f"summary.json: identical ({len(a)} keys; timing keys left out)")
        else:
            different += 1
            keys = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
            print(f"summary.json: differs in {keys}")
    sys.exit(1 if different else 0)


if __name__ == "__main__":
    main()
