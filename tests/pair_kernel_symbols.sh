#!/usr/bin/env bash
# Usage: pair_kernel_symbols.sh OBJECT TABLE
# An extra copy of the pair kernels (CMakeLists.txt, ooze_add_pair_kernels)
# must define no global symbol but its kernel table: a template or inline
# function left global (weak) could be picked by the linker for code built for
# a lesser CPU.
set -euo pipefail
object=$1
table=$2
defined=$(nm -g --defined-only "$object" | awk '{print $3}')
if [ "$defined" != "$table" ]; then
  echo "$object defines global symbols other than $table:" >&2
  echo "$defined" | grep -v -x "$table" | head -20 >&2
  exit 1
fi
echo "$object: only $table is global"
