#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the default scene
# (data/scenes/default.ini), printing the result and where it was written.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
out="${1:-out/default}"
build/rheocap run data/scenes/default.ini -o "$out"
