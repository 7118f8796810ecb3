#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what is missing, builds,
# and opens the sandbox on the default scene; with no display, runs it
# headless with a progress bar and a summary instead. Extra arguments go to
# `ooze view` (or `ooze run`); the default scene is dam_break.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$root/build"
if [ $# -eq 0 ]; then set -- dam_break; fi
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec "$root/build/ooze" view "$@"
fi
echo "run.sh: no display; running headless (ooze run $*)"
exec "$root/build/ooze" run "$@"
