#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (into build-fuzz/, with
# ASan and UBSan) and runs each for OOZE_FUZZ_SECONDS (default 30) from its
# corpus in tests/fuzz/corpus/, seed 1. A crash, a sanitizer report, an input
# slower than 10 s or one past 2 GB fails the run, and the input is kept as
# build-fuzz/<target>_crash-* (or timeout-*, oom-*). New inputs the fuzzer
# finds go to a scratch directory: the committed corpus does not change.
# Usage: scripts/fuzz.sh [scene|state|dataset ...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
build="$root/build-fuzz"
seconds="${OOZE_FUZZ_SECONDS:-30}"
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(scene state dataset)

# The loaders are what is fuzzed: one copy of the pair kernels is enough (OOZE_DISPATCH).
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DOOZE_FUZZ=ON -DOOZE_BUILD_TESTS=OFF -DOOZE_BUILD_BENCHMARKS=OFF \
  -DOOZE_DISPATCH=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target "${targets[@]/%/_fuzzer}"

export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for target in "${targets[@]}"; do
  scratch="$(mktemp -d)"
  echo "fuzz: $target for $seconds s"
  "$build/tests/fuzz/${target}_fuzzer" -seed=1 -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/${target}_" \
    "$scratch" "$root/tests/fuzz/corpus/$target"
  rm -rf "$scratch"
done
