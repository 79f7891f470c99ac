#!/usr/bin/python3
"""softgrain --solve-fc2d on every problem of the fc2d folder (CMake: SOFTGRAIN_FC2D_DIR), checked against an
independent solve of the same problem by another method (Siconos: enumeration for the
2-contact problem, Lemke's pivoting method for the others). Compares the natural-map
errors (both measured the same way, doc/contact.md) and the velocities u = W r + q, not the
impulses (W is singular, so r is not unique).

usage: test_fc2d_against_siconos.py SOFTGRAIN FC2D_FOLDER
Exit 77 (skipped) if the folder or python3-siconos is absent.
"""
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

SKIP = 77


def read_fc2d(path):
    """The Siconos plain fc2d format (dense or CSparse print of W)."""
    lines = [l for l in open(path).read().split("\n") if l.strip()]
    nc = int(lines[1])
    storage = int(lines[2])
    n = 2 * nc
    W = np.zeros((n, n))
    i = 5
    if storage == 0:
        values = []
        i = 6
        while len(values) < n * n:
            values += [float(x) for x in lines[i].split()]
            i += 1
        W = np.array(values).reshape(n, n)
    else:
        i = 8  # sizes, sparse kind, CSparse header, sizes line
        column = -1
        while i < len(lines):
            s = lines[i].split()
            if s[0] == "col":
                column = int(s[1])
            elif len(s) == 3 and s[1] == ":":
                W[int(s[0]), column] = float(s[2])
            else:
                break
            i += 1
    rest = [float(x) for l in lines[i:] for x in l.split()]
    return nc, W, np.array(rest[:n]), np.array(rest[n:n + nc])


def project(x, mu):
    n, t = x
    if abs(t) <= mu * n:
        return x
    if mu * abs(t) <= -n:
        return np.zeros(2)
    a = (n + mu * abs(t)) / (1 + mu * mu)
    return np.array([a, np.sign(t) * mu * a])


def natural_map_error(W, q, mu, r):
    u = W @ r + q
    e = 0.0
    for i in range(len(mu)):
        ri = r[2 * i:2 * i + 2]
        ui = u[2 * i:2 * i + 2].copy()
        ui[0] += mu[i] * abs(ui[1])
        e += np.sum((ri - project(ri - ui, mu[i])) ** 2)
    scale = max(np.linalg.norm(r), np.linalg.norm(u), np.linalg.norm(q))
    return np.sqrt(e) / (scale if scale > 0 else 1.0)


def siconos_solve(sn, W, q, mu, solver):
    nc = len(mu)
    problem = sn.FrictionContactProblem(2, nc, W, q, mu)
    r = np.zeros(2 * nc)
    u = np.zeros(2 * nc)
    options = sn.SolverOptions(solver)
    options.iparam[sn.SICONOS_IPARAM_MAX_ITER] = 100000
    options.dparam[sn.SICONOS_DPARAM_TOL] = 1e-12
    info = sn.fc2d_driver(problem, r, u, options)
    return info, r


def main():
    softgrain, folder = sys.argv[1], sys.argv[2]
    if not os.path.isdir(folder):
        print(f"SKIP: {folder} is absent")
        return SKIP
    try:
        import siconos.numerics as sn
    except ImportError:
        print("SKIP: python3-siconos is not installed")
        return SKIP

    cases = [  # file, tolerance asked of softgrain, Siconos method, velocity tolerance
        ("FC2D_SliderCrankLagrangian00000.dat", 1e-10, sn.SICONOS_FRICTION_2D_ENUM, 1e-8),
        ("fc2d_granularflowonwall_00667_00000.dat", 1e-10, sn.SICONOS_FRICTION_2D_LEMKE, 1e-8),
        ("fc2d_granularflowonwall_02020_00213.dat", 1e-6, sn.SICONOS_FRICTION_2D_LEMKE, 1e-4),
    ]
    # the semismooth Newton method (--method active-set) to round-off on all three
    newton_cases = [
        ("FC2D_SliderCrankLagrangian00000.dat", 1e-12, sn.SICONOS_FRICTION_2D_ENUM, 1e-10),
        ("fc2d_granularflowonwall_00667_00000.dat", 1e-12, sn.SICONOS_FRICTION_2D_LEMKE, 1e-10),
        ("fc2d_granularflowonwall_02020_00213.dat", 1e-12, sn.SICONOS_FRICTION_2D_LEMKE, 1e-8),
    ]
    failures = 0
    for solver, name, tolerance, method, u_tolerance in (
            [("nlgs",) + case for case in cases] + [("active-set",) + case for case in newton_cases]):
        path = os.path.join(folder, name)
        nc, W, q, mu = read_fc2d(path)
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "solution.csv")
            run = subprocess.run([softgrain, "--solve-fc2d", path, "--tolerance",
                                  str(tolerance), "--method", solver, "--output", out],
                                 capture_output=True, text=True)
            line = run.stdout.strip()
            match = re.fullmatch(r"contacts=(\d+) iterations=(\d+) error=(\S+) "
                                 r"seconds=(\S+) sum_rn=(\S+)", line)
            if run.returncode != 0 or not match:
                print(f"FAIL {name}: exit {run.returncode}, output '{line}' {run.stderr}")
                failures += 1
                continue
            data = np.loadtxt(out, delimiter=",", skiprows=1, ndmin=2)
        r = data[:, 1:3].reshape(-1)
        u = data[:, 3:5].reshape(-1)
        error = natural_map_error(W, q, mu, r)
        info, r_ref = siconos_solve(sn, W, q, mu, method)
        error_ref = natural_map_error(W, q, mu, r_ref)
        u_ref = W @ r_ref + q
        du = np.linalg.norm(u - u_ref) / max(1.0, np.linalg.norm(u_ref))
        ok = (int(match.group(1)) == nc and error <= tolerance
              and abs(float(match.group(3)) - error) <= 1e-3 * error + 1e-15
              and np.allclose(u, W @ r + q, atol=1e-12 * max(1.0, np.linalg.norm(u)))
              and error_ref <= 1e-10 and du <= u_tolerance)
        print(f"{'ok  ' if ok else 'FAIL'} {name} ({solver}): contacts={nc} softgrain error={error:.3g} "
              f"(asked {tolerance:g}, {match.group(2)} iterations, {match.group(4)} s); "
              f"independent ({'enumeration' if nc == 2 else 'Lemke'}) error={error_ref:.3g}; "
              f"|u - u_ref|/max(1,|u_ref|) = {du:.3g} (allowed {u_tolerance:g}); "
              f"sum r_n {float(match.group(5)):.6g} vs {r_ref[0::2].sum():.6g}")
        failures += 0 if ok else 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
