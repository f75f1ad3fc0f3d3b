#!/usr/bin/env bash
# Smoke test of `terrell bench` (CTest Bench.JsonSmoke): a tiny run of every section — one
# body moving so that the moving, snapshot and velocity-group paths run, the swarm at k = 1,
# the Embree comparison against a missing pathtracer — then checks that bench.json parses and
# has each section's fields. No timing is asserted: this is about the report, not the speed.
# Usage: tools/bench_smoke.sh TERRELL SOURCE_DIR
set -eu
terrell=${1:?usage: $0 TERRELL SOURCE_DIR}
src=${2:?usage: $0 TERRELL SOURCE_DIR}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$terrell" bench "$src/tests/data/cornell.gltf" --velocity TallBox=0.5,0,0 --width 15 --height 11 --spp 1 \
  --repeat 1 --swarm-max 1 --embree-tutorial "$src/data/scenes/cornell-embree.gltf" \
  --embree-pathtracer "$tmp/no-such-pathtracer" --json "$tmp/bench.json" >"$tmp/out" 2>&1 \
  || { cat "$tmp/out"; exit 1; }
/usr/bin/python3 - "$tmp/bench.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
need = {
    "": ["command", "statistic", "repeat", "threads", "scene", "startup", "memory", "rays", "paths",
         "snapshot_fusion", "swarm", "embree_tutorial"],
    "startup": ["tables_seconds", "load_seconds", "scene_build_seconds", "bvh_build_seconds",
                "before_first_sample_seconds", "exr_write_seconds"],
    "threads": ["render_loop_seconds", "render_loop_speedup", "process_seconds", "process_speedup"],
    "memory": ["triangles", "peak_rss_growth_bytes_per_triangle", "embree_bytes_per_triangle"],
    "rays": ["primary_at_rest", "primary_packets_at_rest", "secondary_at_rest", "primary_moving",
             "primary_watertight", "secondary_watertight", "secondary_rays_source"],
}
missing = [f"{s}.{k}" if s else k for s, keys in need.items() for k in keys if k not in (j[s] if s else j)]
for name in ("primary_at_rest", "secondary_at_rest", "primary_moving"):
    missing += [f"rays.{name}.{k}" for k in ("rays", "bare_seconds", "query_seconds", "query_vs_bare_time")
                if k not in j["rays"].get(name, {})]
packets = j["rays"].get("primary_packets_at_rest", {})
missing += [f"rays.primary_packets_at_rest.{k}" for k in ("single_seconds", "packet_seconds",
            "packet_vs_single_time") if k not in packets]
# The same rays, eight at a time: the same hits (15 x 11 = 165 rays, so the last packet is
# padded).
if packets.get("packet_hits", -1) != packets.get("single_hits", -2) or packets.get("single_hits", 0) <= 0:
    missing.append("rays.primary_packets_at_rest: packets and single rays hit the same")
if j["rays"]["secondary_at_rest"].get("rays", 0) <= 0: missing.append("secondary rays: none generated")
# Embree's own triangles and the watertight ones: the same camera rays hit the same (a leak
# through an edge is far rarer than one in 165 rays).
for name in ("primary_watertight", "secondary_watertight"):
    w = j["rays"].get(name, {})
    missing += [f"rays.{name}.{k}" for k in ("embree_triangles_seconds", "watertight_seconds",
                "watertight_vs_embree_triangles_time") if k not in w]
w = j["rays"].get("primary_watertight", {})
if w.get("watertight_hits", -1) != w.get("embree_triangles_hits", -2) or w.get("watertight_hits", 0) <= 0:
    missing.append("rays.primary_watertight: Embree's triangles and the watertight ones hit the same")
if len(j["paths"]) != 3: missing.append("paths: 3 rows")
if not j["swarm"]["rows"] or j["swarm"]["rows"][0]["k"] != 1: missing.append("swarm.rows[k=1]")
elif j["swarm"]["rows"][0]["triangles"] != j["swarm"]["triangles_per_body"]:
    missing.append("swarm: one body's triangles as triangles_per_body says")
if j["embree_tutorial"].get("status") != "not installed": missing.append("embree_tutorial.status")
if "median" not in j["statistic"]: missing.append("statistic: median")
if missing: sys.exit("bench.json lacks: " + ", ".join(missing))
print("ok: bench.json has every section")
PY
