#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the default scene
# (data/scenes/default.ini), printing the result and where it was written,
# and beside it an effective-medium prediction from the simulated
# single-cell table in data/eta_in (reduced model, milliseconds).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
out="${1:-out/default}"
# --overwrite: running the quick start again replaces its own results
build/rheocap run data/scenes/default.ini -o "$out" --overwrite
echo
echo "effective-medium prediction (Krieger-type model, eq_effmed2_visc_unconf, from"
echo "data/eta_in/rbc_perpendicular_r6.csv): relative viscosity of an RBC suspension"
build/rheocap predict --model krieger --ca 0.001,0.01,0.1 --phi 0.1,0.2,0.3,0.4,0.5 \
  | grep -v '^#' | awk -F, 'NR == 1 {printf "%8s %8s %10s\n", "phi", "Ca", "eta/eta0"; next}
                            {printf "%8s %8s %10.4f\n", $1, $2, $3}'
