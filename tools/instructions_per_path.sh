#!/usr/bin/env bash
# Instructions per path, counted by callgrind (valgrind), of Embree's tutorial path tracer on
# its Cornell box and of terrell on the replica (data/scenes/cornell-embree.gltf), one thread,
# max path length 8, split into what runs inside Embree's traversal and each program's own code
# (BENCHMARKS.md section 5):
#     tools/instructions_per_path.sh TERRELL [PATHTRACER] [MODEL.ecs]
# Each program runs twice, at 4 and at 8 samples per pixel of a 64 x 64 image; the difference
# of the two counts over the difference of paths (16,384) is the cost of a path, with start-up,
# scene loading and output cancelled out. "Embree" is the inclusive count of rtcIntersect1 and
# rtcOccluded1 (for terrell without its watertight triangle test, the user-geometry callbacks
# Embree calls back into, which are terrell's own code); "own" is the rest. Instruction counts
# do not depend on the machine's load, so the two programs compare within one run or across
# runs. Takes about two minutes.
set -euo pipefail
terrell=$1
pathtracer=${2:-pathtracer}
model=${3:-/usr/share/doc/embree3/models/cornell_box.ecs}
here=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# count OUT CMD...: callgrind's totals of CMD: all, Embree's traversal (inclusive), callbacks.
count() {
  local out=$1
  shift
  valgrind --tool=callgrind --callgrind-out-file="$out" "$@" > /dev/null 2>&1
  local all embree callbacks
  all=$(callgrind_annotate "$out" | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}')
  embree=$(callgrind_annotate --inclusive=yes "$out" |
    awk '/:rtcIntersect1 |:rtcOccluded1 / {gsub(",", "", $1); s += $1} END {print s + 0}')
  callbacks=$(callgrind_annotate --inclusive=yes "$out" |
    awk '/intersectTriangle\(|occludedTriangle\(/ {gsub(",", "", $1); s += $1} END {print s + 0}')
  echo "$all $embree $callbacks"
}

paths=$((64 * 64 * 4))
read -r ta4 te4 tc4 < <(count "$tmp/t4" "$terrell" render "$here/data/scenes/cornell-embree.gltf" \
  --width 64 --height 64 --spp 4 --max-depth 8 --threads 1 -q -o "$tmp/t4.exr")
read -r ta8 te8 tc8 < <(count "$tmp/t8" "$terrell" render "$here/data/scenes/cornell-embree.gltf" \
  --width 64 --height 64 --spp 8 --max-depth 8 --threads 1 -q -o "$tmp/t8.exr")
read -r ea4 ee4 ec4 < <(count "$tmp/e4" "$pathtracer" -c "$model" --size 64 64 --spp 4 \
  --max-path-length 8 --threads 1 --legacy --benchmark 0 1)
read -r ea8 ee8 ec8 < <(count "$tmp/e8" "$pathtracer" -c "$model" --size 64 64 --spp 8 \
  --max-path-length 8 --threads 1 --legacy --benchmark 0 1)

python3 - "$paths" "$ta4" "$te4" "$tc4" "$ta8" "$te8" "$tc8" "$ea4" "$ee4" "$ea8" "$ee8" <<'EOF'
import sys
p, ta4, te4, tc4, ta8, te8, tc8, ea4, ee4, ea8, ee8 = map(float, sys.argv[1:])
t_all, t_embree, t_callbacks = (ta8 - ta4) / p, (te8 - te4) / p, (tc8 - tc4) / p
e_all, e_embree = (ea8 - ea4) / p, (ee8 - ee4) / p
t_traversal = t_embree - t_callbacks
print("instructions per path    Embree's traversal   own code   (of which the triangle test)   all")
print(f"Embree tutorial          {e_embree:18.0f}   {e_all - e_embree:8.0f}   {'(inside Embree)':>28s}   {e_all:5.0f}")
print(f"terrell                  {t_traversal:18.0f}   {t_all - t_traversal:8.0f}   {t_callbacks:28.0f}   {t_all:5.0f}")
print(f"terrell own / tutorial own: {(t_all - t_traversal) / (e_all - e_embree):.2f}"
      f" ({(t_all - t_traversal - t_callbacks) / (e_all - e_embree):.2f} without the triangle test)")
EOF
