#!/usr/bin/env bash
# Builds the browser page into build-web/ (or the given directory) from the
# same sources as the desktop: index.html, page.js, page.css, ooze.js and
# ooze.wasm, a static site. Installs what is missing (emscripten, Node, the
# tools that unpack Debian's Box2D source). Uses sudo when not run as root.
# Usage: scripts/build-web.sh [OUT_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/build-web}"

packages=(emscripten nodejs dpkg-dev nlohmann-json3-dev cmake make python3)
"$root/scripts/apt-install.sh" "${packages[@]}"
"$root/scripts/fetch-box2d-source.sh"

# Emscripten's optimiser needs Node to find Debian's JavaScript modules.
export NODE_PATH=/usr/share/nodejs
# Emscripten builds the library variants it lacks into its cache: a copy of
# Debian's when that is not ours to write.
if [ ! -w /usr/share/emscripten/cache ]; then
  export EM_CACHE="$out/emscripten-cache"
  if [ ! -d "$EM_CACHE" ]; then cp -r /usr/share/emscripten/cache "$EM_CACHE"; fi
fi
# nlohmann/json.hpp alone: /usr/include itself would put the host's C library
# before emscripten's.
mkdir -p "$out/include"
ln -sfn /usr/include/nlohmann "$out/include/nlohmann"
emcmake cmake -S "$root/web" -B "$out/cmake" -DCMAKE_BUILD_TYPE=Release \
  -DOOZE_JSON_INCLUDE="$out/include" >/dev/null
cmake --build "$out/cmake" -j"$(nproc)"
cp "$out/cmake/ooze.js" "$out/cmake/ooze.wasm" "$out/"
cp "$root/web/index.html" "$root/web/page.js" "$root/web/page.css" "$out/"
echo "build-web: the page is in $out"
