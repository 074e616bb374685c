#!/usr/bin/env bash
# The one list of granflow's system dependencies (Debian 12 packages) and their installer.
# `make deps` runs this: it installs the missing packages with apt-get when run as root and
# otherwise prints the exact apt-get line and fails. Extra groups: `lammps` (make deps-lammps),
# `bench` (make deps-bench: scipy for bench/fit_scipy.py, run with /usr/bin/python3), `data`
# (make deps-data: h5py and numpy for the data scripts scripts/*.py).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev            # Eigen: small dense/sparse linear algebra
  libsundials-dev          # SUNDIALS: CVODE, IDA, KINSOL, sparse matrices, KLU linear solver
  libsuitesparse-dev       # KLU itself (SUNDIALS' sunlinsol_klu links it)
  libceres-dev             # Ceres Solver: rheology fits, covariance
  libhdf5-dev              # HDF5 C and C++ APIs: profiles, fields, checkpoints
  libgtest-dev libgmock-dev googletest
  libbenchmark-dev         # Google Benchmark
  libcli11-dev             # CLI11: the granflow command line
  libtomlplusplus-dev      # toml++: scene files
  nlohmann-json3-dev       # nlohmann-json: rheology files, validate --json
  gnuplot-nox              # figures
)
if [[ "${1:-}" == "lammps" ]]; then
  packages=(lammps openmpi-bin)
fi
if [[ "${1:-}" == "bench" ]]; then
  packages=(python3-scipy python3-numpy)
fi
if [[ "${1:-}" == "data" ]]; then
  packages=(python3-h5py python3-numpy)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi
line="apt-get install -y --no-install-recommends ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  echo "granflow: missing Debian packages; as root run: apt-get update && $line" >&2
  exit 1
fi
echo "granflow: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
