#!/usr/bin/python3
"""granflow fit against scipy's curve_fit on the same CSV files: CPU time and agreement.

    make bench-fit-scipy        (or: /usr/bin/python3 bench/fit_scipy.py --bench build/bench/fit_bench)

Needs Debian's python3-scipy and python3-numpy (`make deps-bench`). fit_bench --write-csv writes
the files (10^3, 10^4, 10^5 rows, two states, I,mu,phi,q6,mu_std,phi_std); then, for each file
and round, fit_bench --time-csv and the two scipy fits run one after the other (interleaved, so
both see the same load). What is timed, in CPU time of the process:
  granflow  read the CSV, select the bins (q6 < 0.2, q6 > 0.93, I >= 1e-3), fit μ(I) and φ(I) of
            both states with bounds, the covariance scaled by the reduced chi-square
  scipy     np.loadtxt of the same file, the same selection, four curve_fit calls
            (sigma = max(std, 1e-3), absolute_sigma=False: the same scaled covariance), each
            returning its covariance; 'trf' with granflow's bounds, and 'lm' (MINPACK, no bounds:
            they are inactive at these minima, which the agreement column shows)
The starting point of scipy is fixed and generic (granflow finds its own by a scan). Each time is
the median over rounds x repeats. OpenBLAS is held to one thread, as granflow's fit is.
"""
import argparse
import os
import subprocess
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np  # noqa: E402
from scipy.optimize import curve_fit  # noqa: E402

MARGIN = 1e-8  # granflow's kBoundMargin


def friction(I, mu_s, delta, I0):
    return mu_s + delta * I / (I + I0)


def volume_fraction(I, phi_max, a, b):
    return phi_max - a * I**b


def fit_scipy(path, method):
    """Parameters (mu_s, mu_m, I0, phi_max, a, b) and standard errors of both states; CPU ms."""
    start = time.process_time()
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, comments="#", ndmin=2)
    column = {name: data[:, k] for k, name in enumerate(header)}
    states = []
    for state in (column["q6"] < 0.2, column["q6"] > 0.93):
        keep = state & (column["I"] >= 1e-3)
        I = column["I"][keep]
        mu_bounds = ([MARGIN] * 3, [np.inf] * 3)
        phi_bounds = ([MARGIN] * 3, [0.75 - MARGIN, np.inf, np.inf])
        extra_mu = {"bounds": mu_bounds} if method == "trf" else {}
        extra_phi = {"bounds": phi_bounds} if method == "trf" else {}
        p, C = curve_fit(friction, I, column["mu"][keep], p0=[0.3, 0.3, 0.3],
                         sigma=np.maximum(column["mu_std"][keep], 1e-3), absolute_sigma=False,
                         method=method, **extra_mu)
        q, D = curve_fit(volume_fraction, I, column["phi"][keep], p0=[0.6, 0.2, 1.0],
                         sigma=np.maximum(column["phi_std"][keep], 1e-3), absolute_sigma=False,
                         method=method, **extra_phi)
        T = np.array([[1, 0, 0], [1, 1, 0], [0, 0, 1]])  # (mu_s, delta, I0) -> (mu_s, mu_m, I0)
        values = np.concatenate([T @ p, q])
        errors = np.concatenate([np.sqrt(np.diag(T @ C @ T.T)), np.sqrt(np.diag(D))])
        states.append((values, errors))
    return (time.process_time() - start) * 1e3, states


def fit_granflow(bench, path, repeats):
    out = subprocess.run([bench, "--time-csv", path, "--repeats", str(repeats)], check=True,
                         capture_output=True, text=True).stdout.split("\n")
    times = [float(t) for t in out[0].split()[1:]]
    states = []
    for line in out[1:3]:
        v = [float(x) for x in line.split()[1:13]]
        states.append((np.array(v[:6]), np.array(v[6:12])))
    return times, states


def max_relative(a, b, k):
    return max(np.max(np.abs(x[k] - y[k]) / np.abs(y[k])) for x, y in zip(a, b))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bench", default="build/bench/fit_bench")
    parser.add_argument("--dir", default="/tmp/granflow_fit_scipy")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    os.makedirs(args.dir, exist_ok=True)
    files = subprocess.run([args.bench, "--write-csv", args.dir], check=True, capture_output=True,
                           text=True).stdout.split()
    print("granflow fit vs scipy curve_fit: CPU ms (median of %d rounds x %d repeats, interleaved)"
          % (args.rounds, args.repeats))
    print("measured on a shared machine; regenerate the ratios on an idle one.")
    print("ratio = scipy / granflow (> 1: granflow faster); diff = max relative difference of the 12")
    print("parameters (se: of their standard errors) from granflow's")
    print("%8s %10s %10s %7s %9s %9s %10s %7s %9s" % ("rows", "granflow", "scipy trf", "ratio", "diff",
                                                     "se diff", "scipy lm", "ratio", "diff"))
    for path in files:
        rows = int(os.path.basename(path).split("_")[1].split(".")[0])
        ours, trf, lm = [], [], []
        for _ in range(args.rounds):
            t, g = fit_granflow(args.bench, path, args.repeats)
            ours += t
            for _ in range(args.repeats):
                t, s_trf = fit_scipy(path, "trf")
                trf.append(t)
            for _ in range(args.repeats):
                t, s_lm = fit_scipy(path, "lm")
                lm.append(t)
        m, mt, ml = np.median(ours), np.median(trf), np.median(lm)
        print("%8d %10.2f %10.2f %7.2f %9.1e %9.1e %10.2f %7.2f %9.1e" % (
            rows, m, mt, mt / m, max_relative(s_trf, g, 0), max_relative(s_trf, g, 1), ml, ml / m,
            max_relative(s_lm, g, 0)))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
