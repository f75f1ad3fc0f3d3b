#!/usr/bin/env bash
# Fuzz the scene loader: tests/fuzz/run.sh BUILD_DIR SECONDS
#
# Configures a separate Clang build in BUILD_DIR (TERRELL_FUZZ=ON, no tests), builds only
# fuzz_loader (and the rgb2spec table it reads), seeds a corpus from the shipped scenes and the
# test data, and runs libFuzzer for SECONDS. Exits 0 when nothing was found; on a crash, leak,
# timeout or out-of-memory it copies each reproducer to tests/fuzz/crashes/, prints the command
# that reproduces it, and exits 1. No network is needed.
#
# Environment: FUZZ_MAX_LEN (default 131072 bytes; seeds longer than this are left out),
# FUZZ_JOBS (build parallelism, default nproc), FUZZ_ARGS (extra libFuzzer flags).
set -euo pipefail

if [ $# -ne 2 ] || ! [[ "$2" =~ ^[0-9]+$ ]]; then
  echo "usage: $0 BUILD_DIR SECONDS" >&2
  exit 2
fi
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
mkdir -p "$1"
BUILD=$(cd "$1" && pwd)
SECONDS_TOTAL=$2
MAX_LEN=${FUZZ_MAX_LEN:-131072}
JOBS=${FUZZ_JOBS:-$(nproc)}

for tool in clang clang++ cmake; do
  command -v "$tool" >/dev/null || { echo "$0: $tool not found (apt-get install -y clang libclang-rt-14-dev cmake)" >&2; exit 2; }
done

echo "== configuring $BUILD (clang, TERRELL_FUZZ=ON)"
CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release \
  -DTERRELL_FUZZ=ON -DTERRELL_TESTS=OFF -DTERRELL_SANITIZE=OFF >"$BUILD/configure.log" \
  || { cat "$BUILD/configure.log" >&2; exit 2; }
echo "== building fuzz_loader"
cmake --build "$BUILD" -j "$JOBS" --target fuzz_loader
FUZZER="$BUILD/tests/fuzz/fuzz_loader"
[ -x "$FUZZER" ] || { echo "$0: $FUZZER was not built (is the compiler Clang?)" >&2; exit 2; }

# The corpus persists in BUILD_DIR between runs; the seeds are (re)copied each time.
CORPUS="$BUILD/fuzz-corpus"
ARTIFACTS="$BUILD/fuzz-artifacts"
mkdir -p "$CORPUS" "$ARTIFACTS"
rm -f "$ARTIFACTS"/crash-* "$ARTIFACTS"/leak-* "$ARTIFACTS"/timeout-* "$ARTIFACTS"/oom-* "$ARTIFACTS"/slow-unit-*
seeds=0
shopt -s nullglob
for f in "$ROOT"/data/scenes/*.gltf "$ROOT"/tests/data/*.gltf "$ROOT"/tests/data/*.glb \
         "$ROOT"/tests/data/bad/* "$ROOT"/tests/fuzz/regressions/*; do
  [ -f "$f" ] || continue
  if [ "$(stat -c %s "$f")" -gt "$MAX_LEN" ]; then
    echo "   (seed ${f#"$ROOT"/} is longer than FUZZ_MAX_LEN=$MAX_LEN bytes; left out)"
    continue
  fi
  cp "$f" "$CORPUS/seed-$(basename "$(dirname "$f")")-$(basename "$f")"
  seeds=$((seeds + 1))
done
echo "== $seeds seeds, corpus $(find "$CORPUS" -type f | wc -l) files in $CORPUS"

DICT=()
[ -f "$ROOT/tests/fuzz/gltf.dict" ] && DICT=("-dict=$ROOT/tests/fuzz/gltf.dict")

echo "== fuzzing for $SECONDS_TOTAL s"
status=0
# ${FUZZ_ARGS} is split on purpose: it holds extra libFuzzer flags.
# shellcheck disable=SC2086
(cd "$BUILD" && "$FUZZER" -max_total_time="$SECONDS_TOTAL" -max_len="$MAX_LEN" -rss_limit_mb=2048 \
   -timeout=10 -print_final_stats=1 -artifact_prefix="$ARTIFACTS/" "${DICT[@]}" ${FUZZ_ARGS:-} \
   "$CORPUS") 2>&1 | tee "$BUILD/fuzz.log" || status=$?

found=("$ARTIFACTS"/crash-* "$ARTIFACTS"/leak-* "$ARTIFACTS"/timeout-* "$ARTIFACTS"/oom-*)
if [ ${#found[@]} -eq 0 ] && [ "$status" -eq 0 ]; then
  echo "== no crashes in $SECONDS_TOTAL s ($(grep -o 'stat::number_of_executed_units: *[0-9]*' "$BUILD/fuzz.log" | grep -o '[0-9]*$' || echo '?') executions)"
  exit 0
fi
mkdir -p "$ROOT/tests/fuzz/crashes"
echo "== FINDINGS (log: $BUILD/fuzz.log)"
for f in "${found[@]}"; do
  cp "$f" "$ROOT/tests/fuzz/crashes/"
  echo "   $(basename "$f") ($(stat -c %s "$f") bytes) -> tests/fuzz/crashes/$(basename "$f")"
  echo "   reproduce: $FUZZER $ROOT/tests/fuzz/crashes/$(basename "$f")"
done
[ ${#found[@]} -eq 0 ] && echo "   libFuzzer exited with status $status but left no artifact; see $BUILD/fuzz.log"
exit 1
