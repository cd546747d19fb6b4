#!/usr/bin/env bash
# Peak memory per quad of `paraquad mesh --method none` (issue 3 target: at most 200 B/quad),
# from the report's peak_rss_mb (getrusage of the whole process: read, mesh, check, write),
# and the whole process's quads/s.
#   CASES="builtin:key:4000 builtin:pipe:4000 builtin:key:12000"   inputs
#   BIN=build/release/paraquad
# The process's fixed floor (shared libraries: MPI, CBC, Cairo, TBB, libstdc++; GDAL is a module
# loaded only for GIS input) is ~12 MiB, which
# is 54 B/quad at 2.3e5 quads and about 1 B/quad at 1e7.
# Prints one Markdown table row per input.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/release/paraquad}
CASES=${CASES:-"builtin:key:4000 builtin:pipe:4000 builtin:key:12000"}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| input | quads | peak RSS MiB | peak B/quad | wall s | quads/s |"
echo "|---|---:|---:|---:|---:|---:|"
for input in $CASES; do
  base="$work/${input//[:\/]/_}"
  /usr/bin/time -f "%e" -o "$base.time" "$BIN" mesh "$input" --method none -o "$base.msh" \
    --report "$base.json" > /dev/null
  /usr/bin/python3 - "$input" "$(cat "$base.time")" "$base.json" <<'PY'
import json, sys
name, wall, rep = sys.argv[1], float(sys.argv[2]), json.load(open(sys.argv[3]))
q, mb = rep["mesh"]["n_quads"], rep["peak_rss_mb"]
print(f"| {name} | {q} | {mb:.1f} | {mb * 2**20 / q:.0f} | {wall:.2f} | {q / wall:,.0f} |")
PY
done
