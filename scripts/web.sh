#!/usr/bin/env bash
# Builds the browser page (scripts/build-web.sh) and serves it on
# http://127.0.0.1:8000 until interrupted. OOZE_WEB_PORT picks another port.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/build-web.sh" "$root/build-web"
port="${OOZE_WEB_PORT:-8000}"
echo "web: open http://127.0.0.1:$port/ (Ctrl-C stops)"
cd "$root/build-web"
exec python3 -m http.server "$port" --bind 127.0.0.1
