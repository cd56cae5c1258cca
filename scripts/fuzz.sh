#!/usr/bin/env bash
# Long fuzzing of one harness of tests/fuzz (docs/reliability.md, "Fuzzing"):
#   scripts/fuzz.sh TARGET [SECONDS] [libFuzzer options...]
#   scripts/fuzz.sh all [SECONDS]        each target in turn (the CI smoke)
#   scripts/fuzz.sh check                exit 0 if clang can build a fuzzer
# TARGET: scene | eta_in | fit | off.  SECONDS defaults to 600; 0 means
# until -runs=N (give it) or a finding.  Builds the clang + libFuzzer +
# ASan + UBSan harnesses in BUILD_DIR (default build-fuzz; needs
# `scripts/setup.sh --fuzz`), fuzzes with one process from the seeds of
# tests/fuzz/corpus/TARGET into a scratch corpus (BUILD_DIR/corpus/TARGET,
# kept between runs), and on a finding leaves the input in
# BUILD_DIR/crashes/TARGET/ and exits non-zero.  A fixed crashing input
# belongs in tests/fuzz/crashes/TARGET/, where fuzz_replay_TARGET replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
targets=(scene eta_in fit off)
target="${1:?usage: scripts/fuzz.sh scene|eta_in|fit|off|all|check [SECONDS] [libFuzzer options]}"
seconds="${2:-600}"
shift $(($# >= 2 ? 2 : 1))
build="${BUILD_DIR:-build-fuzz}"
cc="${FUZZ_CC:-$(command -v clang-14 || command -v clang || true)}"
if [[ -z "$cc" ]] || ! printf 'int LLVMFuzzerTestOneInput(const char *d, unsigned long n) { return 0; }\n' |
    "$cc" -x c -fsanitize=fuzzer,address,undefined - -o /dev/null 2>/dev/null; then
  echo "fuzz: no clang with libFuzzer (${cc:-clang not found}); run scripts/setup.sh --fuzz" >&2
  exit 2
fi
if [[ "$target" == check ]]; then exit 0; fi
CC="$cc" cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRHEOCAP_FUZZ=ON \
  -DRHEOCAP_NATIVE=OFF >/dev/null
if [[ "$target" == all ]]; then list=("${targets[@]}"); else list=("$target"); fi
cmake --build "$build" -j"$(nproc)" --target "${list[@]/#/fuzz_}" 2>&1 | grep -vE '^\[ *[0-9]+%\]' || true
status=0
for t in "${list[@]}"; do
  exe="$build/fuzz/fuzz_$t"
  test -x "$exe" || { echo "fuzz: $exe was not built" >&2; exit 1; }
  mkdir -p "$build/corpus/$t" "$build/crashes/$t"
  # -timeout: an input slower than 10 s is a hang; -rss_limit_mb: a leak or
  # an unbounded allocation; leaks are findings too (ASan's LeakSanitizer).
  opts=(-timeout=10 -rss_limit_mb=2048 -print_final_stats=1
        -artifact_prefix="$build/crashes/$t/")
  if ((seconds > 0)); then opts+=(-max_total_time="$seconds"); fi
  echo "== fuzz $t: $seconds s, $(lscpu | sed -n 's/^Model name: *//p')"
  if ! ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "$exe" "${opts[@]}" "$@" "$build/corpus/$t" "tests/fuzz/corpus/$t"; then
    echo "fuzz $t: FINDING, input in $build/crashes/$t/" >&2
    status=1
  fi
done
exit $status
