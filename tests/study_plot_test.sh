#!/usr/bin/env bash
# Tests apps/study_plot.py: for each study kind, writes a small synthetic CSV (for sweep also
# tiny PNG frames), runs the script and checks exit 0, PNG signatures and parseable SVG; then
# checks that bad input (missing column, missing file, no rows, missing frame) exits 2 with
# one line on stderr naming the file and the problem.
# Usage: tests/study_plot_test.sh apps/study_plot.py data/cie1931_2deg_360_830_1nm.csv
set -u
script=$(realpath "${1:?usage: $0 SCRIPT CIE_TABLE}")
cie=$(realpath "${2:?usage: $0 SCRIPT CIE_TABLE}")
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

is_png() { [ "$(head -c 8 "$1" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; }
is_svg() { "$py" -c 'import sys, xml.etree.ElementTree as E
sys.exit(0 if E.parse(sys.argv[1]).getroot().tag.endswith("svg") else 1)' "$1" 2>/dev/null; }

# run_ok KIND CSV PREFIX [options]: exit 0, PNG + SVG written (and the contact sheet for sweep)
run_ok() {
    local kind=$1 csv=$2 prefix=$3 rc before=$failures; shift 3
    "$py" "$script" "$kind" "$csv" "$prefix" --cie "$cie" "$@" 2>"$tmp/err"; rc=$?
    if [ "$rc" != 0 ]; then fail "$kind: exit $rc: $(cat "$tmp/err")"; return; fi
    is_png "$prefix.png" || fail "$kind: $prefix.png is not a PNG"
    is_svg "$prefix.svg" || fail "$kind: $prefix.svg is not SVG XML"
    if [ "$kind" = sweep ]; then is_png "$prefix-contact.png" || fail "sweep: no contact sheet"; fi
    [ "$failures" = "$before" ] && echo "ok: $kind"
}

# run_bad KIND CSV WORD: exit 2, one line on stderr naming the file and containing WORD
run_bad() {
    local kind=$1 csv=$2 word=$3 rc before=$failures
    "$py" "$script" "$kind" "$csv" "$tmp/bad" --cie "$cie" 2>"$tmp/err"; rc=$?
    [ "$rc" = 2 ] || fail "$kind $(basename "$csv"): exit $rc, wanted 2"
    [ "$(wc -l <"$tmp/err")" = 1 ] || fail "$kind $(basename "$csv"): stderr is not one line: $(cat "$tmp/err")"
    grep -q -- "$(basename "$csv")" "$tmp/err" || fail "$kind: stderr does not name the file: $(cat "$tmp/err")"
    grep -q -- "$word" "$tmp/err" || fail "$kind: stderr does not name '$word': $(cat "$tmp/err")"
    [ "$failures" = "$before" ] && echo "ok: $kind $(basename "$csv") -> exit 2: $(cat "$tmp/err")"
}

cat >"$tmp/speed.csv" <<'EOF'
series,geometry,doppler,slice_dt,epsilon,spp,wavelengths,seconds,de2000_mean,de2000_p95,spectral_relerr,rgb_relmse,holes,smear,pareto,de2000_estimated
exact,lightcone,exact,nan,nan,16,4,0.8,3.4,7.9,0.6,0.02,0,0,1,0.9
exact,lightcone,exact,nan,nan,64,4,3.2,1.7,4.0,0.3,0.005,0,0,1,0.95
exact,lightcone,exact,nan,nan,256,4,12.8,0.85,2.0,0.15,0.001,0,0,1,1
"exact, 1 wavelength",lightcone,exact,nan,nan,16,1,0.5,5.1,11,0.9,0.04,0,0,1,1.05
"exact, 1 wavelength",lightcone,exact,nan,nan,64,1,2.0,2.6,6.1,0.45,0.01,0,0,0,0.9
snapshot δ=0.31 ε=δ/2,snapshot,exact,0.31,0.155,16,4,0.2,3.6,8,0.62,0.02,0.001,0.002,1,0.95
snapshot δ=0.31 ε=δ/2,snapshot,exact,0.31,0.155,64,4,0.8,2.2,5,0.4,0.01,0.001,0.002,0,1
snapshot δ=0.08 ε=δ/2,snapshot,exact,0.08,0.04,16,4,0.3,3.5,8,0.61,0.02,0,0.001,0,1.05
snapshot δ=0.08 ε=δ/2,snapshot,exact,0.08,0.04,64,4,1.2,1.8,4.2,0.32,0.006,0,0.001,0,0.9
galilean,galilean,exact,nan,nan,16,4,0.15,9.5,20,2.1,0.2,0,0,1,0.95
galilean,galilean,exact,nan,nan,64,4,0.6,9.1,19,nan,0.2,0,0,0,1
paper Doppler,lightcone,paper,nan,nan,64,4,3.3,4.2,9,inf,0.05,0,0,0,nan
EOF
run_ok speed-accuracy "$tmp/speed.csv" "$tmp/out/speed" --title "test scene"

cat >"$tmp/stability.csv" <<'EOF'
probe,parameter,value,seconds,nonfinite,holes,smear,outside_share,energy_ratio,de2000_mean
speed,|beta|,0,1.0,0,0,0,0,1.0,0.05
speed,|beta|,0.5,1.0,0,0,0,0.0002,1.0,0.08
speed,|beta|,0.9,1.1,0,0.0001,0,0.001,1.0001,0.2
speed,|beta|,0.99,1.2,0,0.0005,0,0.004,1.002,0.6
speed,|beta|,0.9999,1.3,2,0.002,0,0.02,1.03,2.5
window,epsilon/delta,0.1,2.0,0,0.004,0.001,0,1,0.4
window,epsilon/delta,0.5,1.5,0,0.001,0.003,0,1,0.3
window,epsilon/delta,1,1.2,0,0,0.006,0,1,0.35
offset,offset (m),0.001,1,0,0,0,0,1,0.05
offset,offset (m),1,1,0,0,0,0,1,0.05
offset,offset (m),1000,1,0,0,0,0,1,0.06
grazing,incidence (deg),0,1,0,0,0,0,1,0.1
grazing,incidence (deg),89.9,1,1,0,0,0,1,0.9
shift,doppler factor,0.5,1,0,0,0,0.01,1,2
shift,doppler factor,2,1,0,0,0,0.01,1,2.2
EOF
run_ok stability "$tmp/stability.csv" "$tmp/out/stability" --title "test scene"

mkdir -p "$tmp/frames"
"$py" - "$tmp" <<'EOF' || fail "could not write the sweep data"
import sys, numpy as np, matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
d, rows = sys.argv[1], ["model,beta,x,y,Y,doppler,frame,x_se,y_se,Y_se"]
track = {"lorentz": [(0.52, 0.41), (0.44, 0.40), (0.35, 0.36), (0.31, 0.32), (0.27, 0.28)],
         "sfarti2009": [(0.48, 0.41), (0.42, 0.39), (0.35, 0.36), (0.32, 0.33), (0.30, 0.31)]}
for model, pts in track.items():
    for b, (x, y) in zip((-0.6, -0.3, 0.0, 0.3, 0.6), pts):
        img = np.ones((12, 16, 3)) * [min(1, 2 * x), 0.6, min(1, 3 * (1 - x - y))]
        name = f"frames/{model}_{b:+.1f}.png"
        plt.imsave(f"{d}/{name}", img)
        D = ((1 + b) / (1 - b)) ** 0.5
        frame = f"{d}/{name}" if model == "lorentz" else name  # absolute and relative paths
        rows.append(f"{model},{b},{x},{y},{D ** 4:.3f},{D:.3f},{frame},0.004,0.003,0.01")
rows.append("sfarti2009,0.9,nan,nan,nan,nan,,nan,nan,nan")  # a failed render: no point, no frame
open(f"{d}/sweep.csv", "w").write("\n".join(rows) + "\n")
EOF
run_ok sweep "$tmp/sweep.csv" "$tmp/out/sweep" --title "test scene"

# bad input
sed 's/,pareto$//; s/,[01]$//' "$tmp/speed.csv" >"$tmp/no_pareto.csv"
run_bad speed-accuracy "$tmp/no_pareto.csv" "pareto"
cut -d, -f1-9 "$tmp/stability.csv" >"$tmp/no_de.csv"
run_bad stability "$tmp/no_de.csv" "de2000_mean"
head -1 "$tmp/sweep.csv" >"$tmp/header_only.csv"
run_bad sweep "$tmp/header_only.csv" "no data rows"
awk -F, -v OFS=, 'NR == 2 { $7 = "frames/missing.png" } 1' "$tmp/sweep.csv" >"$tmp/lost_frame.csv"
run_bad sweep "$tmp/lost_frame.csv" "missing.png"
run_bad stability "$tmp/does_not_exist.csv" "cannot read"

if [ "$failures" -gt 0 ]; then echo "$failures failure(s)"; exit 1; fi
echo "all study_plot tests passed"
