#!/usr/bin/python3
"""Newton iterations and results for kappa/mu = 1e1 ... 1e6 on the annulus and Cook's
membrane, and the annulus compressed to lambda_a = 0.3, as a Markdown table.

usage: postprocess/stiff_table.py [--softgrain build/softgrain] [--work out/stiff]
Run from the repository root (the prm files include prm/verification/...).
"""
import argparse
import json
import os
import subprocess
import sys


def run(softgrain, work, name, base, overrides):
    folder = os.path.join(work, name)
    os.makedirs(folder, exist_ok=True)
    prm = os.path.join(folder, "run.prm")
    with open(prm, "w") as f:
        f.write(f"include {base}\nset Output directory = {folder}\n{overrides}\n")
    result = subprocess.run([softgrain, prm], capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"stiff_table: {name} failed:\n{result.stderr}")
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--softgrain", default="build/softgrain")
    parser.add_argument("--work", default="out/stiff")
    args = parser.parse_args()

    rows = []
    for ratio in [1e1, 1e2, 1e3, 1e4, 1e5, 1e6]:
        material = f"subsection Material\n set Bulk to shear ratio = {ratio:g}\nend"
        a = run(args.softgrain, args.work, f"annulus_{ratio:g}",
                "prm/verification/annulus.prm", material)
        c = run(args.softgrain, args.work, f"cook_{ratio:g}",
                "prm/verification/cook_membrane.prm", material)
        rows.append((f"{ratio:g}", a, c))
    closure = run(args.softgrain, args.work, "annulus_closure",
                  "prm/verification/annulus_cavity_closure.prm", "")

    print("| kappa/mu | annulus P_in/mu | rel. error vs incompressible | Newton its (steps, cuts) "
          "| Cook tip u_y | Newton its (steps, cuts) |")
    print("|---|---|---|---|---|---|")
    for ratio, a, c in rows:
        print(f"| {ratio} | {a['inner_pressure_over_mu']:.6f} | {a['relative_error']:.2e} | "
              f"{a['newton_iterations']} ({a['load_steps']}, {a['step_cuts']}) | "
              f"{c['tip_displacement_y']:.4f} | {c['newton_iterations']} "
              f"({c['load_steps']}, {c['step_cuts']}) |")
    print()
    print(f"Annulus to lambda_a = 0.3 (kappa/mu = {closure['kappa_over_mu']:g}, Q2, "
          f"{closure['cells']} cells): P_in/mu = {closure['inner_pressure_over_mu']:.5f} "
          f"(exact incompressible {closure['exact_inner_pressure_over_mu']:.5f}, rel. error "
          f"{closure['relative_error']:.2e}), {closure['newton_iterations']} Newton iterations "
          f"in {closure['load_steps']} steps with {closure['step_cuts']} cuts, "
          f"J in [{closure['J_min']:.3f}, {closure['J_max']:.3f}]")


if __name__ == "__main__":
    main()
