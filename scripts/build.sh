#!/usr/bin/env bash
# Configures and builds into BUILD_DIR (default build/).  Extra arguments go
# to cmake, e.g. scripts/build.sh -DRHEOCAP_SANITIZE=ON.
# --mpi: the MPI build (OpenMPI + parallel HDF5, after scripts/setup.sh --mpi)
# into BUILD_DIR (default build-mpi/): mpirun -np P build-mpi/rheocap run ...
set -euo pipefail
cd "$(dirname "$0")/.."
default=build
args=()
for a in "$@"; do
  if [[ "$a" == "--mpi" ]]; then
    default=build-mpi
    args+=(-DRHEOCAP_MPI=ON)
  else
    args+=("$a")
  fi
done
build="${BUILD_DIR:-$default}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" ${args[@]+"${args[@]}"} >/dev/null
# the `|| true` belongs to grep alone (it exits 1 when every line is a
# progress line): under pipefail the pipeline's status stays the build's
cmake --build "$build" -j"${BUILD_JOBS:-$(nproc)}" 2>&1 | { grep -vE '^\[ *[0-9]+%\]' || true; }
test -x "$build/rheocap"
