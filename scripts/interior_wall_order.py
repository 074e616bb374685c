#!/usr/bin/env python3
"""Copies of profiles files whose wall columns take the order of the column beside them.

    scripts/interior_wall_order.py OUT_FOLDER PROFILES.h5 ...

A bin against a flat sidewall has in-layer neighbours on one side only, and its q6 reads about
0.5 in a disordered flow (data/runs/README.md). To see what the rheology gains or loses from those
bins' q6, each copy (OUT_FOLDER/<the file's path below data/profiles/, else its name>) has the mean
and std q6 of its first and last columns replaced by those of the second and second-to-last; every
other dataset is the original's. Fit and validate the copies as the originals
(docs/findings.md, "What the rheology interpolates").

Needs h5py and numpy (`make deps-data`).
"""
import os
import shutil
import sys

import h5py


def copy_with_interior_wall_order(source, target):
    os.makedirs(os.path.dirname(target) or ".", exist_ok=True)
    partial = target + ".partial"
    shutil.copyfile(source, partial)
    try:
        with h5py.File(partial, "r+") as f:
            for group in ("mean", "std"):
                q6 = f[group + "/q6"][:]
                if q6.ndim != 2 or q6.shape[1] < 3:
                    raise ValueError(f"{group}/q6 has shape {q6.shape}: no interior column beside the walls")
                q6[:, 0] = q6[:, 1]
                q6[:, -1] = q6[:, -2]
                f[group + "/q6"][...] = q6
        os.replace(partial, target)
    finally:
        if os.path.exists(partial):
            os.remove(partial)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    out = sys.argv[1]
    for source in sys.argv[2:]:
        marker = "data/profiles/"
        name = source.split(marker, 1)[1] if marker in source else os.path.basename(source)
        target = os.path.join(out, name)
        if os.path.abspath(target) == os.path.abspath(source):
            sys.exit(f"interior_wall_order.py: {target}: would overwrite its input")
        try:
            copy_with_interior_wall_order(source, target)
        except (OSError, KeyError, ValueError) as e:
            sys.exit(f"interior_wall_order.py: {source}: {e}")


if __name__ == "__main__":
    main()
