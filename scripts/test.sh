#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test.
# OOZE_SANITIZE=1 builds and tests under AddressSanitizer and UBSan instead
# (in build-sanitize/).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
if [ "${OOZE_SANITIZE:-0}" = "1" ]; then
  build="$root/build-sanitize"
  OOZE_BUILD_TYPE=RelWithDebInfo "$root/scripts/build.sh" "$build" -DOOZE_SANITIZE=ON
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  build="$root/build"
  "$root/scripts/build.sh" "$build"
fi
cd "$build"
ctest --output-on-failure -j"$(nproc)" --timeout 900
