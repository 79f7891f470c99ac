#!/usr/bin/python3
"""softgrain's NLGS against Siconos' fc2d NSGS on the problems of the fc2d folder, at the
same tolerance: iterations, seconds, both errors measured the same way (the natural map
of doc/contact.md, u = W r + q), and the time ratio. Needs python3-siconos.

usage: bench/bench_fc2d_siconos.py [SOFTGRAIN] [FC2D_FOLDER]
(FC2D_FOLDER defaults to SOFTGRAIN_FC2D_DIR of build/CMakeCache.txt)
"""
import os
import re
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "cli"))
from test_fc2d_against_siconos import natural_map_error, read_fc2d  # noqa: E402


def cmake_fc2d_folder(root):
    """SOFTGRAIN_FC2D_DIR as configured in build/CMakeCache.txt"""
    cache = os.path.join(root, "build", "CMakeCache.txt")
    if os.path.exists(cache):
        for line in open(cache):
            if line.startswith("SOFTGRAIN_FC2D_DIR:"):
                return line.split("=", 1)[1].strip()
    sys.exit("bench_fc2d_siconos: give the fc2d folder (no build/CMakeCache.txt names one)")


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    softgrain = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "build", "softgrain")
    folder = sys.argv[2] if len(sys.argv) > 2 else cmake_fc2d_folder(root)
    try:
        import siconos.numerics as sn
    except ImportError:
        sys.exit("bench_fc2d_siconos: python3-siconos is not installed")
    print(f"{'problem':42s} {'tol':>7s} | {'softgrain its':>13s} {'error':>9s} {'s':>9s} | "
          f"{'siconos its':>11s} {'error':>9s} {'s':>9s} | {'speed-up':>8s}")
    for name, tol in [("FC2D_SliderCrankLagrangian00000.dat", 1e-10),
                      ("fc2d_granularflowonwall_00667_00000.dat", 1e-10),
                      ("fc2d_granularflowonwall_02020_00213.dat", 1e-6)]:
        path = os.path.join(folder, name)
        nc, W, q, mu = read_fc2d(path)
        out = subprocess.run([softgrain, "--solve-fc2d", path, "--tolerance", str(tol)],
                             capture_output=True, text=True).stdout
        m = re.search(r"iterations=(\d+) error=(\S+) seconds=(\S+)", out)
        its, err, sec = int(m.group(1)), float(m.group(2)), float(m.group(3))
        problem = sn.FrictionContactProblem(2, nc, W, q, mu)
        r = np.zeros(2 * nc)
        u = np.zeros(2 * nc)
        options = sn.SolverOptions(sn.SICONOS_FRICTION_2D_NSGS)
        options.iparam[sn.SICONOS_IPARAM_MAX_ITER] = 100000
        options.dparam[sn.SICONOS_DPARAM_TOL] = tol
        start = time.perf_counter()
        sn.fc2d_driver(problem, r, u, options)
        sic_sec = time.perf_counter() - start
        sic_err = natural_map_error(W, q, mu, r)
        print(f"{name:42s} {tol:7.0e} | {its:13d} {err:9.2e} {sec:9.4f} | "
              f"{options.iparam[sn.SICONOS_IPARAM_ITER_DONE]:11d} {sic_err:9.2e} {sic_sec:9.4f} | "
              f"{sic_sec / sec:8.1f}")
    print("(Siconos' fc2d_driver takes W dense; its NSGS cost per sweep is O(n^2) here, "
          "softgrain's O(nnz).)")


if __name__ == "__main__":
    main()
