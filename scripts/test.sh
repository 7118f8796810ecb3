#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test.
# OOZE_SANITIZE=1 builds and tests under AddressSanitizer and UBSan instead
# (in build-sanitize/). OOZE_WERROR=1 makes every warning an error (CI).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
if [ "${OOZE_SANITIZE:-0}" = "1" ]; then
  build="$root/build-sanitize"
  OOZE_BUILD_TYPE=RelWithDebInfo "$root/scripts/build.sh" "$build" -DOOZE_SANITIZE=ON \
    -DOOZE_WERROR="${OOZE_WERROR:-0}"
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  build="$root/build"
  # The browser page too: its tests compare it with this build (tests/web).
  "$root/scripts/build-web.sh" "$root/build-web"
  "$root/scripts/build.sh" "$build" -DOOZE_WERROR="${OOZE_WERROR:-0}" \
    -DOOZE_WEB_DIR="$root/build-web"
fi
cd "$build"
exclude=()
if [ "${OOZE_SANITIZE:-0}" = "1" ]; then
  # The longest physics-outcome tests (8 to 40 s of release time each, ten
  # times that under the sanitizers) run in the release stage only; their code
  # paths are exercised under the sanitizers by the shorter tests (bodies'
  # determinism, save/load and momentum; the multi-material tests; the
  # sources' renumbering).
  exclude=(-LE slow)  # the tests labelled slow in tests/CMakeLists.txt
fi
ctest --output-on-failure -j"$(nproc)" --timeout 900 "${exclude[@]}"
