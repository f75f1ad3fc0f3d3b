#!/usr/bin/env bash
# One spectral regression case (tests/regression/CMakeLists.txt):
#   check.sh TERRELL REFERENCE OUTPUT SCENE [render options...] -- [compare options...]
# renders SCENE with the options to OUTPUT and compares it with REFERENCE through
# `terrell compare --max ...`: exit 0 within the thresholds, 1 above them (the metrics that
# exceeded are named), 2 when there is no reference or the render failed, 3 when the files
# cannot be compared (compare's own status for trouble).
set -uo pipefail
terrell=$1 reference=$2 output=$3 scene=$4
shift 4
render=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do render+=("$1"); shift; done
[ $# -gt 0 ] && shift
mkdir -p "$(dirname "$output")"
if [ ! -f "$reference" ]; then
  echo "$reference: no reference image (make bless writes it)" >&2
  exit 2
fi
"$terrell" render "$scene" "${render[@]}" -o "$output" -q || exit 2
"$terrell" compare "$reference" "$output" "$@"
