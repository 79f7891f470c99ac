#!/usr/bin/env python3
"""Compares two statistics.csv files in every column that is not a timing (a name
ending in "seconds"), as text: byte for byte. Exit 0 if equal, 1 with the first
difference otherwise."""
import csv
import sys


def table(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        sys.exit(f"{path}: empty")
    header = rows[0]
    keep = [i for i, name in enumerate(header) if not name.endswith("seconds")]
    return [header[i] for i in keep], [[row[i] for i in keep] for row in rows[1:]]


names_a, rows_a = table(sys.argv[1])
names_b, rows_b = table(sys.argv[2])
if names_a != names_b:
    sys.exit(f"columns differ: {names_a} / {names_b}")
if len(rows_a) != len(rows_b):
    print(f"{len(rows_a)} rows against {len(rows_b)}")
    sys.exit(1)
for r, (a, b) in enumerate(zip(rows_a, rows_b)):
    for name, x, y in zip(names_a, a, b):
        if x != y:
            print(f"row {r + 1}, column {name}: {x} against {y}")
            sys.exit(1)
print(f"equal: {len(rows_a)} rows, {len(names_a)} non-timing columns")
