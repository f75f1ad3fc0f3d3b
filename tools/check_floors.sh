#!/usr/bin/env bash
# The floors' rule read from the sources: every `#include "FOLDER/..."` of a file names its own
# floor or one below (CMakeLists.txt, "The floors"). The include roots already fail the build of
# a .cpp that climbs; this catches a header that climbs and is only ever included from above,
# where the root of the including floor would find it. Run at every build (target `floors`).
# tools/check_floors.sh SOURCE_DIR [STAMP]
set -euo pipefail
cd "$1"
# A file's floor -> the folders it may include.
may() {
  case $1 in
    util/*) echo "util" ;;
    spectral/*) echo "util spectral" ;;
    core/*) echo "util spectral core" ;;
    io/*) echo "util spectral core io" ;;
    apps/job/*) echo "util spectral core io apps/job" ;;
    apps/rgb2spec_opt.cpp) echo "util spectral" ;;
    apps/*) echo "util spectral core io apps/job apps/cli" ;;
    python/*) echo "util spectral core io apps/job python" ;;
  esac
}
failed=0
while IFS= read -r file; do
  allowed=" $(may "$file") "
  while IFS=: read -r line target; do
    # the folder: apps/job and apps/cli are floors of their own, every other folder is one
    case $target in apps/*) folder=$(cut -d/ -f1-2 <<<"$target") ;; *) folder=${target%%/*} ;; esac
    [[ $target == */* ]] || continue   # beside the file itself
    if [[ $allowed != *" $folder "* ]]; then
      echo "$file:$line: #include \"$target\" climbs a floor (${file%/*}/ may include:$allowed)" >&2
      failed=1
    fi
  done < <(grep -n -oP '^\s*#\s*include\s*"\K[^"]+' "$file")
done < <(find util spectral core io apps python -name '*.h' -o -name '*.cpp' | sort)
[ $failed -eq 0 ] || exit 1
[ $# -lt 2 ] || touch "$2"
