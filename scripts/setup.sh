#!/usr/bin/env bash
# Installs the Debian 12 packages rheocap needs, and only those missing.
# Idempotent: a second run installs nothing.  Usage: scripts/setup.sh [--plots] [--fuzz] [--mpi] [--palabos]
set -euo pipefail
pkgs=(cmake make gcc pkg-config git libsundials-dev libgsl-dev libhdf5-dev
      liblapacke-dev libopenblas-dev libinih-dev libcjson-dev zlib1g-dev)
# Plots in docs/ are regenerated with gnuplot/matplotlib; tests do not need them.
# The fuzz harnesses (scripts/fuzz.sh) need clang with libFuzzer's runtime
# (libclang_rt.fuzzer) and clang's OpenMP; the default build does not.
for opt in "$@"; do
  case "$opt" in
    --plots) pkgs+=(gnuplot-nox python3-matplotlib python3-numpy python3-h5py) ;;
    --fuzz) pkgs+=(clang-14 libclang-rt-14-dev libomp-14-dev) ;;
    # the MPI build (scripts/build.sh --mpi): OpenMPI and the HDF5 built on it
    --mpi) pkgs+=(libopenmpi-dev openmpi-bin libhdf5-openmpi-dev) ;;
    # the peer of `bench mpi` (bench/peers/palabos_couette.cpp): Palabos 1.5r1 and g++
    --palabos) pkgs+=(libplb-dev g++ libopenmpi-dev openmpi-bin) ;;
    *) echo "setup: unknown option '$opt' (--plots, --fuzz, --mpi, --palabos)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "setup: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
