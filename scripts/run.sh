#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what is missing, builds,
# and runs the default scene headless with a progress bar and a summary.
# Extra arguments go to `ooze run` (default: dam_break).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$root/build"
if [ $# -eq 0 ]; then set -- dam_break; fi
exec "$root/build/ooze" run "$@"
