#!/usr/bin/env bash
# The floors (CMakeLists.txt, "The floors"): an include that climbs a floor fails the build.
# tests/floors/check.sh CXX FLOORS_DIR
# For each floor's include root, a header of its own folder must be found (the real build
# checks the floors below), and one of every folder above it must be "No such file or
# directory". Each check preprocesses one line.
set -uo pipefail
CXX=$1
FLOORS=$(cd "$2" && pwd)
# One light header per folder (no third-party includes), so that a positive check finds it.
declare -A HEADER=(
  [util]=util/error.h [spectral]=spectral/spectrum.h [core]=core/lorentz.h [io]=io/messages.h
  [apps/job]=apps/job/option_values.h [apps/cli]=apps/cli/options.h [python]=python/options.h)
# Floor: its own folder, then the folders it must not include.
declare -A MAY=(
  [util]=util [spectral]=spectral [core]=core [io]=io [job]=apps/job [cli]=apps/cli
  [python]=apps/job)   # python/'s own headers need pybind11 and Python.h: the floor below
declare -A MUST_NOT=(
  [util]="spectral core io apps/job apps/cli python" [spectral]="core io apps/job apps/cli python"
  [core]="io apps/job apps/cli python" [io]="apps/job apps/cli python" [job]="apps/cli python"
  [cli]="python" [python]="apps/cli")
# An empty folder as the compiler's working directory: nothing beside the input to find.
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
failed=0
for floor in util spectral core io job cli python; do
  [ -d "$FLOORS/$floor" ] || { echo "FAIL: no include root $FLOORS/$floor"; failed=1; continue; }
  for folder in ${MAY[$floor]}; do
    h=${HEADER[$folder]}
    if ! out=$(echo "#include \"$h\"" | "$CXX" -std=c++17 -E -I"$FLOORS/$floor" -x c++ - -o /dev/null 2>&1); then
      echo "FAIL: floor $floor cannot include $h:"; echo "$out" | head -3; failed=1
    fi
  done
  for folder in ${MUST_NOT[$floor]}; do
    h=${HEADER[$folder]}
    out=$(echo "#include \"$h\"" | "$CXX" -std=c++17 -E -I"$FLOORS/$floor" -x c++ - -o /dev/null 2>&1)
    if [ $? -eq 0 ] || ! grep -q "$h: No such file or directory" <<<"$out"; then
      echo "FAIL: floor $floor includes $h, a floor above it:"; echo "$out" | head -3; failed=1
    else
      echo "ok: $floor cannot include $h"
    fi
  done
done
exit $failed
