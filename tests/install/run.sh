#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then configures, builds and
# runs tests/install (a separate project using find_package(ooze)) against it.
set -euo pipefail
build="$1"
source_dir="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
test -x "$work/prefix/bin/ooze"
test -f "$work/prefix/include/ooze/world.hpp"
test -f "$work/prefix/share/ooze/scenes/dam_break.json"
cmake -S "$source_dir" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
output="$("$work/consumer/consumer")"
echo "$output"
case "$output" in
  *"particles, t = 0.167"*) ;;
  *) echo "unexpected output from the installed-package consumer"; exit 1 ;;
esac
case "$output" in
  *"pair kernels: "*"; in use: "*) ;;
  *) echo "the installed-package consumer did not list the pair kernels"; exit 1 ;;
esac
"$work/prefix/bin/ooze" check dam_break
