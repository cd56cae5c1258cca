#!/usr/bin/env bash
# Configures and builds into BUILD_DIR (default build/).  Extra arguments go
# to cmake, e.g. scripts/build.sh -DRHEOCAP_SANITIZE=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" "$@" >/dev/null
cmake --build "$build" -j"$(nproc)" 2>&1 | grep -vE '^\[ *[0-9]+%\]' || true
test -x "$build/rheocap"
