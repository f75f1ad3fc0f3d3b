#!/usr/bin/env bash
# One spectral regression case (tests/regression/CMakeLists.txt):
#   check.sh TERRELL REFERENCE OUTPUT SCENE [render options...] -- [compare options...]
# renders SCENE with the options to OUTPUT and compares it with REFERENCE through
# `terrell compare` with the compare options (--statistical): exit 0 when they agree, 2 when
# they differ beyond their noise (the smallest p and its region are printed), 3 when the files
# cannot be compared, and 4 when there is no reference or the render failed.
set -uo pipefail
terrell=$1 reference=$2 output=$3 scene=$4
shift 4
render=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do render+=("$1"); shift; done
[ $# -gt 0 ] && shift
mkdir -p "$(dirname "$output")"
if [ ! -f "$reference" ]; then
  echo "$reference: no reference image (make bless writes it)" >&2
  exit 4
fi
"$terrell" render "$scene" "${render[@]}" -o "$output" -q || exit 4
"$terrell" compare "$reference" "$output" "$@"
