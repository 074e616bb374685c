#!/usr/bin/python3
"""granflow's DEM against LAMMPS's gran/hooke/history on the same flowing states, worker for
worker: particle-steps per second, min / median / max over interleaved rounds, and the ratios.

    /usr/bin/python3 bench/lammps_throughput.py --bench build/bench/dem_bench --reference DIR \\
        [--rounds 3] [--sizes 3000,9000] [--workers 1,2] [--steps 5000] [--warm 500]

DIR holds LAMMPS's deck and flowing restarts of the reference scene (Lx 20, Lz 10, beta 28 deg,
mu_pw 1e-4, L3 contacts, dt 1e-4): in.flow and flow_N_0.0001.restart, N flowing particles 2 time
units after the tilt. Both engines run the same state and the same steps:
  granflow  dem_bench --dataN on the data file LAMMPS writes from the restart (written once into
            the working folder), W OpenMP threads, skin 0.2
  LAMMPS    mpirun -np W lmp -in in.flow (W MPI ranks, processors * 1 1, skin 0.1 as in the deck);
            Debian's build has no OPENMP package, so there is no -sf omp row (the script says
            which packages the lmp on PATH has)
  rate      flowing particles x timed steps / wall time of the timed steps (LAMMPS: its "Loop
            time" of the second run)
Each round runs every (size, workers) on granflow and then on LAMMPS, so both see the same load:
measure on an otherwise idle machine (the load average is printed), never on a busy one, where
MPI's polling ranks and any barrier lose their core to the other work.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile


def granflow_rate(bench, data, size, workers, steps, warm):
    out = subprocess.run([bench, f"--data{size}", data, "--sizes", str(size), "--threads", str(workers),
                          "--steps", str(steps), "--warm", str(warm)],
                         check=True, capture_output=True, text=True).stdout
    rows = [line.split() for line in out.splitlines() if line.startswith(str(size))]
    if not rows or rows[-1][1] != "lammps":
        sys.exit(f"lammps_throughput: dem_bench did not time the LAMMPS state of N = {size}:\n{out}")
    return float(rows[-1][3])


def lammps_rate(reference, size, workers, steps, warm, folder):
    restart = os.path.join(reference, f"flow_{size}_0.0001.restart")
    log = os.path.join(folder, f"log_{size}_{workers}.lammps")
    command = ["mpirun", "--allow-run-as-root", "-np", str(workers), "lmp", "-log", log, "-screen", "none",
               "-var", "N", str(size), "-var", "mupw", "0.0001", "-var", "rst", restart,
               "-var", "warm", str(warm), "-var", "meas", str(steps), "-in", os.path.join(reference, "in.flow")]
    subprocess.run(command, check=True, cwd=folder, capture_output=True, text=True)
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", open(log).read())
    if len(loops) < 2 or int(loops[-1][2]) != steps:
        sys.exit(f"lammps_throughput: {log} has no timed run of {steps} steps")
    return size * steps / float(loops[-1][0])


def data_file(reference, size, folder):
    """The data file LAMMPS writes from the restart (atoms, velocities), which dem_bench reads."""
    path = os.path.join(folder, f"flow_{size}.data")
    if not os.path.exists(path):
        restart = os.path.join(reference, f"flow_{size}_0.0001.restart")
        subprocess.run(["lmp", "-log", "none", "-screen", "none"], check=True, cwd=folder, text=True,
                       input=f"read_restart {restart}\nwrite_data {path}\n", capture_output=True)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bench", required=True, help="build/bench/dem_bench")
    parser.add_argument("--reference", required=True, help="folder with in.flow and flow_N_0.0001.restart")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--sizes", default="3000,9000")
    parser.add_argument("--workers", default="1,2")
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--warm", type=int, default=500)
    parser.add_argument("--folder", default=".", help="working folder (data files, LAMMPS logs)")
    a = parser.parse_args()
    sizes = [int(s) for s in a.sizes.split(",")]
    workers = [int(w) for w in a.workers.split(",")]
    for size in sizes:
        for name in ("in.flow", f"flow_{size}_0.0001.restart"):
            if not os.path.exists(os.path.join(a.reference, name)):
                sys.exit(f"lammps_throughput: {os.path.join(a.reference, name)}: no such file")
    help_text = subprocess.run(["lmp", "-h"], capture_output=True, text=True).stdout
    packages = re.search(r"Installed packages:\s*(.*?)\n\s*\n", help_text, re.S)
    has_openmp = packages is not None and "OPENMP" in packages.group(1).split()
    a.folder = os.path.abspath(a.folder)
    os.makedirs(a.folder, exist_ok=True)
    data = {size: data_file(a.reference, size, a.folder) for size in sizes}

    load = open("/proc/loadavg").read().split()[:3]
    rates = {}  # (engine, size, workers) -> per round
    with tempfile.TemporaryDirectory(prefix="lammps_throughput_", dir=a.folder) as folder:
        for _ in range(a.rounds):
            for size in sizes:
                for w in workers:
                    rates.setdefault(("granflow", size, w), []).append(
                        granflow_rate(a.bench, data[size], size, w, a.steps, a.warm))
                    rates.setdefault(("lammps", size, w), []).append(
                        lammps_rate(a.reference, size, w, a.steps, a.warm, folder))

    print(f"granflow DEM against LAMMPS gran/hooke/history on LAMMPS's flowing states of the reference channel "
          f"(Lx 20, Lz 10, beta 28 deg, mu_pw 1e-4), {a.steps} timed steps after {a.warm}, {a.rounds} interleaved rounds")
    print(f"load average before the rounds: {' '.join(load)}; granflow: OpenMP threads; LAMMPS: MPI ranks"
          + ("" if has_openmp else " (this lmp has no OPENMP package: no -sf omp rows)"))
    print("particle-steps/s as min / median / max; ratio = granflow / LAMMPS (median, and round by round)")
    print(f"{'N':>6} {'workers':>7}  {'granflow':>29}  {'LAMMPS':>29}  {'ratio':>6}  per round")
    def spread(r):
        return f"{min(r):.3e} / {statistics.median(r):.3e} / {max(r):.3e}"

    for size in sizes:
        for w in workers:
            g, l = rates[("granflow", size, w)], rates[("lammps", size, w)]
            per_round = ", ".join(f"{x / y:.2f}" for x, y in zip(g, l))
            print(f"{size:>6} {w:>7}  {spread(g):>29}  {spread(l):>29}  "
                  f"{statistics.median(g) / statistics.median(l):>6.2f}  {per_round}")
    for size in sizes:
        if len(workers) > 1:
            g1, l1 = statistics.median(rates[("granflow", size, workers[0])]), statistics.median(rates[("lammps", size, workers[0])])
            for w in workers[1:]:
                gw, lw = statistics.median(rates[("granflow", size, w)]), statistics.median(rates[("lammps", size, w)])
                print(f"N = {size}: {w} workers over {workers[0]}: granflow {gw / g1:.2f}x, LAMMPS {lw / l1:.2f}x")


if __name__ == "__main__":
    main()
