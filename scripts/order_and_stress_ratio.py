#!/usr/bin/env python3
"""Where the flowing bulk orders: the in-layer q6 against the continuum's stress ratio.

    scripts/order_and_stress_ratio.py PROFILES.h5... [--dumps DUMP...]

For every profiles file, the bulk bins (every column but the two beside each sidewall; the
rows whose mean φ over the width exceeds 0.45, without the lowest two, beside the base, and the
highest three, at the surface) are grouped by the continuum measure of the stress ratio
(docs/physics.md "Two friction measures"):

    μ_c = √(σxy² + σxz²) / P_h,   P_h = ρp g cos β ∫_y^H φ dy′,

and the table gives each group's mean q6 and its number of bins. The last table pools the files.

With --dumps, particle snapshots of one flow (LAMMPS text dumps with id, type, x, y, z, radius,
vx; type 1 the mobile particles) of a scene with frictionless sidewalls: the layer-averaged φ
and vx, the inertial number I = (∂vx/∂y) d / √(P/ρp) with P = ρp g cos β ∫_y^H φ dy′, where the
steady momentum balance fixes μ = tan β at every height, and the spacing of the layers in y
(the peaks of the autocorrelation of the number density in 0.02 d bins, at 0.3–0.7 d and
0.7–1.2 d).
"""
import argparse
import math
import sys

import h5py
import numpy as np

RHO_P = 6.0 / math.pi  # particle density: a sphere of diameter 1 has mass 1
BANDS = np.arange(0.20, 0.80, 0.05)


def scene_value(f, key):
    value = f["scene"].attrs[key]
    return float(value)


def hydrostatic_pressure(phi, dy, beta):
    """P_h at every bin: ρp g cos β (½ φ_i + Σ_{j>i} φ_j) Δy (NaN φ counts as empty)."""
    p = np.nan_to_num(phi)
    above = np.cumsum(p[::-1], axis=0)[::-1] - p
    return RHO_P * math.cos(beta) * (0.5 * p + above) * dy


def bulk_bins(path):
    with h5py.File(path, "r") as f:
        m = f["mean"]
        y = f["grid/y"][:]
        beta = math.radians(scene_value(f, "channel.inclination_deg"))
        phi, q6 = m["phi"][:], m["q6"][:]
        tau = np.hypot(m["stress_xy"][:], m["stress_xz"][:])
        mu_c = tau / hydrostatic_pressure(phi, y[1] - y[0], beta)
        label = f"beta {scene_value(f, 'channel.inclination_deg'):g}, mu_pw {scene_value(f, 'channel.wall_friction'):g}"
    dense = np.where(np.nanmean(phi, axis=1) > 0.45)[0]
    rows, cols = dense[2:-3], np.arange(2, q6.shape[1] - 2)
    q, mu = q6[np.ix_(rows, cols)].ravel(), mu_c[np.ix_(rows, cols)].ravel()
    ok = np.isfinite(q) & np.isfinite(mu)
    return label, q[ok], mu[ok]


def band_cells(q, mu):
    cells = []
    for lo in BANDS:
        k = (mu >= lo) & (mu < lo + 0.05)
        cells.append(f"{q[k].mean():.2f} ({k.sum()})" if k.sum() >= 3 else "")
    return cells


def profiles_table(paths):
    header = "| profile | scene | " + " | ".join(f"{lo:.2f}–{lo + 0.05:.2f}" for lo in BANDS) + " |"
    print("Mean bulk q6 (number of bins) by the stress ratio mu_c:\n")
    print(header)
    print("|" + "---|" * (len(BANDS) + 2))
    all_q, all_mu = [], []
    for path in paths:
        label, q, mu = bulk_bins(path)
        all_q.append(q), all_mu.append(mu)
        name = path.rsplit("/", 1)[-1].removesuffix(".h5")
        print(f"| {name} | {label} | " + " | ".join(band_cells(q, mu)) + " |")
    q, mu = np.concatenate(all_q), np.concatenate(all_mu)
    print("| all | | " + " | ".join(band_cells(q, mu)) + " |")
    print("\nFraction of the pooled bulk bins with q6 > 0.5:\n")
    print("| mu_c | bins | q6 > 0.5 |\n|---|---|---|")
    for lo, hi in ((0.0, 0.45), (0.45, 0.50), (0.50, 0.55), (0.55, 0.60), (0.60, 9.0)):
        k = (mu >= lo) & (mu < hi)
        if k.sum():
            print(f"| {lo:.2f}–{hi:.2f} | {k.sum()} | {np.mean(q[k] > 0.5):.2f} |")


def read_dump(path):
    with open(path) as f:
        lines = f.read().split("\n")
    at = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    columns = lines[at].split()[2:]
    data = np.array([[float(v) for v in line.split()] for line in lines[at + 1:] if line.strip()])
    return {name: data[:, c] for c, name in enumerate(columns)}


def dumps_table(paths, beta_deg, length, width):
    beta = math.radians(beta_deg)
    edges = np.arange(0.0, 44.0, 2.0)
    vx_sum, phi_sum, diameters = np.zeros(len(edges) - 1), np.zeros(len(edges) - 1), []
    density = []
    for path in paths:
        frame = read_dump(path)
        mobile = frame["type"] == 1
        y, vx, r = frame["y"][mobile], frame["vx"][mobile], frame["radius"][mobile]
        diameters.append(2.0 * r)
        volume = 4.0 / 3.0 * math.pi * r ** 3
        band = np.digitize(y, edges) - 1
        for b in range(len(edges) - 1):
            k = band == b
            vx_sum[b] += vx[k].mean() if k.any() else np.nan
            phi_sum[b] += volume[k].sum() / ((edges[1] - edges[0]) * length * width)
        counts, _ = np.histogram(y[(y > 5.0) & (y < 30.0)], bins=np.arange(5.0, 30.0 + 1e-9, 0.02))
        density.append(counts - counts.mean())
    vx, phi = vx_sum / len(paths), phi_sum / len(paths)
    d = float(np.mean(np.concatenate(diameters)))
    yc = 0.5 * (edges[1:] + edges[:-1])
    pressure = hydrostatic_pressure(phi[:, None], edges[1] - edges[0], beta)[:, 0]
    shear_rate = np.gradient(vx, yc)
    inertial = shear_rate * d / np.sqrt(pressure / RHO_P)
    print(f"\n{len(paths)} snapshots; mu = tan beta = {math.tan(beta):.3f} at every height in a steady flow\n")
    print("| y | phi | vx | I |\n|---|---|---|---|")
    for b in range(len(yc)):
        if phi[b] > 0.3:
            print(f"| {yc[b]:.0f} | {phi[b]:.3f} | {vx[b]:.2f} | {inertial[b]:.3f} |")
    auto = np.mean([np.correlate(n, n, "full")[len(n) - 1:] for n in density], axis=0)
    for lo, hi in ((15, 35), (35, 60)):  # the first and second neighbour layer: 0.3–0.7 d, 0.7–1.2 d
        lag = lo + int(np.argmax(auto[lo:hi]))
        print(f"\nlayer peak of the density autocorrelation at {lag * 0.02:.2f} d: {auto[lag] / auto[0]:.2f} of its zero-lag value")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("profiles", nargs="*")
    parser.add_argument("--dumps", nargs="*", default=[])
    parser.add_argument("--inclination", type=float, default=22.0, help="beta of the dumps' scene (deg)")
    parser.add_argument("--length", type=float, default=10.0)
    parser.add_argument("--width", type=float, default=10.0)
    args = parser.parse_args()
    if not args.profiles and not args.dumps:
        parser.error("give profiles files or --dumps")
    if args.profiles:
        profiles_table(args.profiles)
    if args.dumps:
        dumps_table(args.dumps, args.inclination, args.length, args.width)
    return 0


if __name__ == "__main__":
    sys.exit(main())
