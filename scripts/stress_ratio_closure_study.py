#!/usr/bin/env python3
"""Leave-one-scene-out of two order closures on the DEM's q6 maps, the stress taken from the DEM.

    scripts/stress_ratio_closure_study.py PROFILES.h5...

The shipped closure (docs/physics.md "Order-field closure") and the same field with a local order
source that follows the flow's stress ratio:

    wall:          q6 − ℓ²∇²q6 = q_d
    stress_ratio:  q6 − ℓ²∇²q6 = q_d + (q_o − q_d) / (1 + exp((μ_c − μ*)/w))

both with q6 = q_w at the sidewalls, q_d at the base and the free surface, ℓ = ℓ0 + ℓ1 μpw, and
μ_c = √(σxy² + σxz²)/P_h the continuum's stress ratio (scripts/order_and_stress_ratio.py), here
the DEM's own. Each map is solved on its bin grid below the mean free surface by the same finite
volumes as continuum/order_field (five-point, Dirichlet values half a bin beyond the outer
centres) and compared at the bins with a q6. For every file, both closures are fitted
(unweighted least squares, scipy) to the other files and predict its map; the table gives the
RMS of the prediction over its bins, and the fits to all files last.

This is a study: the stress of a prediction would be the continuum's, not the DEM's.
"""
import math
import sys

import h5py
import numpy as np
import scipy.optimize
import scipy.sparse
import scipy.sparse.linalg

RHO_P = 6.0 / math.pi


def free_surface(y, phi_column, dy):
    """The height where φ falls to half its largest value (fitting::free_surface_height)."""
    phi = np.nan_to_num(phi_column)
    half = 0.5 * phi.max()
    if phi[-1] >= half:
        return y[-1] + 0.5 * dy
    for i in range(len(y) - 2, -1, -1):
        if phi[i] >= half:
            return y[i] + (phi[i] - half) / (phi[i] - phi[i + 1]) * (y[i + 1] - y[i])
    return 0.0


class Map:
    def __init__(self, path):
        with h5py.File(path, "r") as f:
            a = f["scene"].attrs
            self.name = path.rsplit("/", 1)[-1].removesuffix(".h5")
            self.mu_pw = float(a["channel.wall_friction"])
            beta = math.radians(float(a["channel.inclination_deg"]))
            width = float(a["channel.width"])
            dy = float(a["measure.bin_dy"])
            y, z = f["grid/y"][:], f["grid/z"][:]
            m = f["mean"]
            phi, q6 = m["phi"][:], m["q6"][:]
            tau = np.hypot(m["stress_xy"][:], m["stress_xz"][:])
        p = np.nan_to_num(phi)
        pressure = RHO_P * math.cos(beta) * (0.5 * p + (np.cumsum(p[::-1], axis=0)[::-1] - p)) * dy
        H = np.mean([free_surface(y, phi[:, k], dy) for k in range(len(z))])
        rows = int(np.sum(y < H))
        self.ny, self.nz = rows, len(z)
        yf = np.concatenate([[0.0], 0.5 * (y[1:rows] + y[:rows - 1]), [H]])
        zf = np.concatenate([[-0.5 * width], 0.5 * (z[1:] + z[:-1]), [0.5 * width]])
        self.yc, self.zc, self.yf, self.zf = y[:rows], z, yf, zf
        with np.errstate(invalid="ignore", divide="ignore"):
            mu_c = tau[:rows] / pressure[:rows]
        # Bins without a stress ratio (no pressure) take their column's nearest one below.
        for k in range(self.nz):
            for j in range(rows):
                if not np.isfinite(mu_c[j, k]):
                    mu_c[j, k] = mu_c[j - 1, k] if j > 0 else np.nanmean(mu_c[:, k])
        self.mu_c = mu_c.ravel()
        q = q6[:rows].ravel()
        self.cells = np.where(np.isfinite(q))[0]
        self.q6 = q[self.cells]

    def operators(self):
        """M (cell areas), L (the five-point −∇², area-weighted) and the boundary couplings of
        the walls and of the base and surface, so that q − ℓ²∇²q = f reads
        (M + ℓ² L) q = M f + ℓ² (b_wall q_w + b_other q_d)."""
        ny, nz = self.ny, self.nz
        dyc, dzc = np.diff(self.yf), np.diff(self.zf)
        area = np.outer(dyc, dzc).ravel()
        rows, cols, vals = [], [], []
        b_wall, b_other = np.zeros(ny * nz), np.zeros(ny * nz)
        for j in range(ny):
            for k in range(nz):
                c = j * nz + k
                links = [(j + dj, k, dzc[k], self.yf[j + (dj > 0)], self.yc[j], b_other, 0 <= j + dj < ny, "y")
                         for dj in (-1, 1)]
                links += [(j, k + dk, dyc[j], self.zf[k + (dk > 0)], self.zc[k], b_wall, 0 <= k + dk < nz, "z")
                          for dk in (-1, 1)]
                for jj, kk, face_length, face, centre, boundary, inside, axis in links:
                    if inside:
                        other = self.yc[jj] if axis == "y" else self.zc[kk]
                        t = face_length / abs(other - centre)
                        rows += [c, c]
                        cols += [c, jj * nz + kk]
                        vals += [t, -t]
                    else:
                        t = face_length / abs(face - centre)
                        rows.append(c), cols.append(c), vals.append(t)
                        boundary[c] += t
        L = scipy.sparse.csc_matrix((vals, (rows, cols)), shape=(ny * nz, ny * nz))
        return scipy.sparse.diags(area).tocsc(), L, b_wall, b_other

    def solve(self, length, source, q_wall, q_other):
        if not hasattr(self, "ops"):
            self.ops = self.operators()
        M, L, b_wall, b_other = self.ops
        s = length * length
        return scipy.sparse.linalg.spsolve(M + s * L, M @ source + s * (b_wall * q_wall + b_other * q_other))

    def model(self, theta, form):
        q_d, q_w, l0, l1 = theta[:4]
        length = l0 + l1 * self.mu_pw
        if length <= 0:
            return None
        if form == "wall":
            source = np.full(self.ny * self.nz, q_d)
        else:
            q_o, mu_star, w = theta[4:]
            x = np.clip((self.mu_c - mu_star) / max(w, 1e-4), -50, 50)
            source = q_d + (q_o - q_d) / (1.0 + np.exp(x))
        return self.solve(length, source, q_w, q_d)[self.cells]


START = {"wall": [0.05, 0.95, 1.0, 20.0], "stress_ratio": [0.05, 0.95, 1.0, 5.0, 0.8, 0.47, 0.03]}
BOUNDS = {"wall": ([0, 0, 0.05, 0], [1, 1, 50, 500]),
          "stress_ratio": ([0, 0, 0.05, 0, 0, 0.2, 0.005], [1, 1, 50, 500, 1, 0.8, 0.3])}


def fit(maps, form):
    def residuals(theta):
        parts = []
        for m in maps:
            q = m.model(theta, form)
            parts.append(np.full(len(m.q6), 10.0) if q is None else q - m.q6)
        return np.concatenate(parts)
    r = scipy.optimize.least_squares(residuals, START[form], bounds=BOUNDS[form], x_scale="jac")
    return r.x


def rms(m, theta, form):
    return float(np.sqrt(np.mean((m.model(theta, form) - m.q6) ** 2)))


def main():
    maps = [Map(p) for p in sys.argv[1:]]
    print("| held out | mu_pw | q6 RMS, wall closure | q6 RMS, stress-ratio closure |\n|---|---|---|---|")
    for i, m in enumerate(maps):
        others = maps[:i] + maps[i + 1:]
        print(f"| {m.name} | {m.mu_pw:g} | {rms(m, fit(others, 'wall'), 'wall'):.3f} | "
              f"{rms(m, fit(others, 'stress_ratio'), 'stress_ratio'):.3f} |", flush=True)
    for form in ("wall", "stress_ratio"):
        theta = fit(maps, form)
        print(f"\nall files, {form}: " + ", ".join(f"{v:.3g}" for v in theta) +
              f"; in-sample RMS {np.sqrt(np.mean(np.concatenate([(m.model(theta, form) - m.q6) ** 2 for m in maps]))):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
