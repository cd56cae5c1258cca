#!/usr/bin/env bash
# Installs what is missing, builds and runs the test suite (all tests but
# the long "validation" label; `scripts/test.sh --all` runs those too).
# With CI=true: warnings are errors, and the quick tests also run under
# AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
select=(-LE validation)
if [[ "${1:-}" == "--all" ]]; then select=(); fi
werror=OFF
if [[ "${CI:-}" == "true" ]]; then werror=ON; fi
BUILD_DIR=build scripts/build.sh -DRHEOCAP_WERROR=$werror
(cd build && ctest --output-on-failure -j"$(nproc)" "${select[@]}")
if [[ "${CI:-}" == "true" ]]; then
  echo "== quick tests under AddressSanitizer + UndefinedBehaviorSanitizer =="
  BUILD_DIR=build-asan BUILD_TYPE=Debug scripts/build.sh -DRHEOCAP_WERROR=ON -DRHEOCAP_SANITIZE=ON
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
     ctest --output-on-failure -j"$(nproc)" -L quick)
  # Fuzz smoke (docs/reliability.md, "Fuzzing"): each libFuzzer harness for
  # a few seconds from its seeds, ASan + UBSan on; a finding fails CI.  The
  # long runs are scripts/fuzz.sh TARGET SECONDS.
  echo "== fuzz smoke: 5 s per harness =="
  scripts/setup.sh --fuzz
  BUILD_DIR=build-fuzz-smoke scripts/fuzz.sh all 5
fi
