#!/usr/bin/env bash
# Installs the Debian packages kspin needs to build, test and benchmark (Debian 12).
# Run it as root, or as a user who may use sudo.
set -euo pipefail
# ninja-build: CI builds with Ninja. gnuplot-nox: the RL plot script (scripts/plot_returns.sh) renders PNGs with it.
# libmujoco-dev: the MuJoCo adapter example (examples/mujoco/); libmujoco-samples: its test on
# Debian's sample humanoid. libopenmpi-dev + openmpi-bin: seed sweeps over MPI ranks (mpirun).
# pybind11-dev + python3-dev: the Python module (python/); python3-numpy, -pytest, -networkx and
# -scipy: its tests (38 s more here, 45 MB). python3-torch is left out: its test skips without it,
# and it costs another 62 s (141 MB, 168 packages); install it for that test.
packages=(cmake ninja-build g++ make libeigen3-dev catch2 libbenchmark-dev libnlopt-dev gnuplot-nox
          libmujoco-dev libmujoco-samples libopenmpi-dev openmpi-bin
          pybind11-dev python3-dev python3-numpy python3-pytest python3-networkx python3-scipy)
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if ! command -v sudo >/dev/null 2>&1; then
    echo "install-deps.sh: not root and sudo is not installed; run it as root: su -c 'bash scripts/install-deps.sh'" >&2
    exit 1
  fi
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update
$sudo apt-get install -y --no-install-recommends "${packages[@]}"
