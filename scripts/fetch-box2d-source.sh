#!/usr/bin/env bash
# Unpacks Debian's Box2D 2.4.1 source package into third_party/box2d, which
# the native build (CMakeLists.txt) and the browser build (web/CMakeLists.txt)
# compile into the library (cmake/box2d_source.cmake says why). Adds a deb-src
# line for bookworm main when apt has none. Uses sudo when not run as root.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
dest="$root/third_party/box2d"
if [ -f "$dest/include/box2d/box2d.h" ]; then exit 0; fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
if ! grep -rqsE '^(Types:.*deb-src|deb-src )' /etc/apt/sources.list /etc/apt/sources.list.d/; then
  echo "fetch-box2d-source: adding a deb-src line for bookworm main"
  $sudo tee /etc/apt/sources.list.d/ooze-deb-src.sources >/dev/null <<'SOURCES'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SOURCES
  $sudo apt-get update -qq
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
(cd "$work" && apt-get source --download-only -qq box2d=2.4.1-3 2>/dev/null ||
  (cd "$work" && apt-get source --download-only -qq box2d))
dsc="$(ls "$work"/box2d_*.dsc | head -n 1)"
mkdir -p "$root/third_party"
rm -rf "$dest.tmp"
dpkg-source -x "$dsc" "$dest.tmp" >/dev/null
mv "$dest.tmp" "$dest"
echo "fetch-box2d-source: Box2D source in $dest"
