#!/usr/bin/env python3
"""Keep the snapshot frames of a run's measured sets in a compact, self-timed LAMMPS dump.

    scripts/compact_snapshots.py DUMP... --profiles PROFILES.h5 [--checkpoint CHECKPOINT.h5] -o OUT.dump

Writes the particles frames of the dumps whose time lies in the profile's sets, (t0, t0 + n T]
with t0 = /measurement measurement_start, T = set_time, n = sets, each frame once (a step dumped
twice keeps its last copy), in step order, with
  - "ITEM: TIME" before each step (from the frame's own, or from the checkpoint's /run time and
    steps: t = t_c + (step - step_c) dt, for dumps written before granflow's snapshots carried it);
  - the columns id type x y z vx vy vz diameter, positions to 1e-6 relative, velocities to four
    digits: what `granflow remeasure` and `granflow profiles` read (no contacts: a stress cannot be
    re-measured from positions).
Compress the result with `xz -9` to commit it; `xz -dk` gives back the dump.

Needs h5py and numpy (`make deps-data`).
"""
import argparse
import sys

import h5py


def frames(path):
    """(time or None, step, header lines, rows) of every particles frame of a dump, in file order."""
    with open(path) as f:
        lines = f.read().split("\n")
    i, time = 0, None
    while i < len(lines):
        if not lines[i]:
            i += 1
            continue
        if lines[i] == "ITEM: TIME":
            time = float(lines[i + 1])
            i += 2
            continue
        if lines[i] != "ITEM: TIMESTEP":
            sys.exit(f"{path}:{i + 1}: expected ITEM: TIMESTEP")
        step = int(lines[i + 1])
        count = int(lines[i + 3])
        box = lines[i + 4:i + 8]
        columns = lines[i + 8].split()[2:]
        rows = lines[i + 9:i + 9 + count]
        if len(rows) != count:
            sys.exit(f"{path}: truncated frame of step {step}")
        yield time, step, box, columns, rows
        i += 9 + count
        time = None


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dumps", nargs="+")
    parser.add_argument("--profiles", required=True)
    parser.add_argument("--checkpoint")
    parser.add_argument("-o", "--output", required=True)
    args = parser.parse_args()

    with h5py.File(args.profiles, "r") as p:
        m = p["measurement"].attrs
        t0, set_time, sets = float(m["measurement_start"]), float(m["set_time"]), int(m["sets"])
        dt = float(p["scene"].attrs["run.dt"])
    clock = None
    if args.checkpoint:
        with h5py.File(args.checkpoint, "r") as c:
            clock = (float(c["run"].attrs["time"]), int(c["run"].attrs["steps"]))

    kept = {}
    for path in args.dumps:
        for time, step, box, columns, rows in frames(path):
            if time is None:
                if clock is None:
                    sys.exit(f"{path}: frame of step {step} has no ITEM: TIME; give --checkpoint")
                time = clock[0] + (step - clock[1]) * dt
            if t0 + 0.5 * dt < time <= t0 + sets * set_time + 0.5 * dt:
                kept[step] = (time, box, columns, rows)

    want = ["id", "type", "x", "y", "z", "vx", "vy", "vz", "diameter"]
    with open(args.output, "w") as out:
        for step in sorted(kept):
            time, box, columns, rows = kept[step]
            index = [columns.index(name) for name in want]
            out.write(f"ITEM: TIME\n{time:.17g}\nITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(rows)}\n")
            out.write("\n".join(box) + "\nITEM: ATOMS " + " ".join(want) + "\n")
            for row in rows:
                v = row.split()
                x = [float(v[k]) for k in index]
                out.write(f"{int(x[0])} {int(x[1])} {x[2]:.7g} {x[3]:.7g} {x[4]:.7g} {x[5]:.4g} {x[6]:.4g} {x[7]:.4g} {x[8]:.6g}\n")
    print(f"{args.output}: {len(kept)} frames of {sets} sets from t = {t0:g}")


if __name__ == "__main__":
    main()
