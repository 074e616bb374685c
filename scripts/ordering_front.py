#!/usr/bin/env python3
"""The ordering front of a DEM run set by set: a markdown table for data/runs/README.md.

    scripts/ordering_front.py SET1.h5 SET2.h5 ...  (profiles of one set each: granflow average --sets K)

Each set's profile may have a re-measured twin SETk_remeasured.h5 beside it (granflow remeasure),
whose q6_3d gives the crystalline region. On the centre line (the two columns nearest z = 0),
below H − 1 (H the top of the highest bin with phi >= 0.3): the largest q6 and the highest bin
with q6 >= 0.5 (the in-layer order front); from the twin, the largest q6_3d and the lowest and
highest bins with q6_3d >= 0.3 (the crystal: disordered bins read 0.15-0.24, the ordered layer
0.36-0.40; docs/physics.md).

Needs h5py and numpy (`make deps-data`).
"""
import os
import sys

import h5py
import numpy as np


def centre(h, name):
    m = h["mean/" + name][:]
    nz = m.shape[1]
    return 0.5 * (m[:, nz // 2 - 1] + m[:, nz // 2]) if nz % 2 == 0 else m[:, nz // 2]


def main():
    print("| set | after the tilt | flow rate | centre-line q6: largest, front (q6 ≥ 0.5) "
          "| q6_3d: largest, crystal (q6_3d ≥ 0.3) from – to |")
    print("|---|---|---|---|---|")
    for path in sys.argv[1:]:
        with h5py.File(path, "r") as h:
            y = h["grid/y"][:]
            phi = centre(h, "phi")
            top = max(y[i] for i in range(len(y)) if phi[i] >= 0.3) + 0.5
            below = y < top - 1.0
            q6 = centre(h, "q6")
            front = max([y[i] for i in range(len(y)) if below[i] and q6[i] >= 0.5], default=0.0)
            m = h["measurement"].attrs
            start = m["measurement_start"] - m["tilt_time"]
            first = int(m["first_set"]) if "first_set" in m else 1
            row = f"| {first} | {start:.0f}–{start + m['set_time']:.0f} | {h['sets/flow_rate'][0]:.0f} " \
                  f"| {np.nanmax(q6[below]):.2f}, {front:.1f} |"
        twin = path[:-3] + "_remeasured.h5"
        if os.path.exists(twin):
            with h5py.File(twin, "r") as r:
                q3 = centre(r, "q6_3d")
                crystal = [y[i] for i in range(len(y)) if below[i] and q3[i] >= 0.3]
                span = f"{min(crystal):.1f} – {max(crystal):.1f}" if crystal else "none"
                row += f" {np.nanmax(q3[below]):.2f}, {span} |"
        else:
            row += " – |"
        print(row)


if __name__ == "__main__":
    main()
