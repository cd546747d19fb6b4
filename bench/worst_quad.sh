#!/usr/bin/env bash
# Issue 21, item 4: the partitioned mesh's worst quad and singular vertices against the
# sequential mesh's, on island-rich coasts: the Gulf of Mexico at 2 km and 400 m, and a
# generated skerry coast of 1 000 islands (bench/coast_gen.py seed 7) at its generator's
# size (89.665 m) and at 45 and 30 m. Each region is meshed with --method none and with
# -k 16, 64 and 256; prints one markdown row per run: SJ min, SJ mean, singular vertices,
# boundary vertices off the input, and the SJ min's difference from the sequential mesh's
# with the singular vertices' ratio to it. Exits 1 when a run fails, or, with MAX_DROP=D,
# when a partitioned run's SJ min is more than D below the sequential one's. Run from the
# repository root:
#   bash bench/worst_quad.sh        (BIN=build/release/paraquad, THREADS=2,
#                                    REGIONS="gulf2000 gulf400 skerry90 skerry45 skerry30",
#                                    KS="16 64 256", MAX_DROP="")
set -uo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/release/paraquad}
THREADS=${THREADS:-2}
REGIONS=${REGIONS:-gulf2000 gulf400 skerry90 skerry45 skerry30}
KS=${KS:-16 64 256}
MAX_DROP=${MAX_DROP:-}
PY=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
gulf=data/gulf_of_mexico.poly.gz
skerry=$work/skerry.geojson
if [[ $REGIONS == *skerry* ]]; then
  $PY bench/coast_gen.py 7 "$skerry" --islands 1000 --pairs 5 --fjords 3 --pinches 2 || exit 1
fi
echo "commit $(git rev-parse --short HEAD 2> /dev/null || echo '?'), $(date -u +%FT%TZ), binary $BIN, threads $THREADS"
echo
echo "| region | method | quads | SJ min | SJ mean | singular vertices | off input | Δ SJ min, × singular |"
echo "|---|---|---|---|---|---|---|---|"
status=0
for name in $REGIONS; do
  case $name in
    gulf2000) input=$gulf size=2000 ;;
    gulf400) input=$gulf size=400 ;;
    skerry90) input=$skerry size=89.665 ;;
    skerry45) input=$skerry size=45 ;;
    skerry30) input=$skerry size=30 ;;
    *) echo "unknown region $name" >&2; exit 2 ;;
  esac
  for m in none $KS; do
    if [[ $m == none ]]; then opt=(--method none); else opt=(-k "$m"); fi
    report=$work/${name}_$m.json
    if ! "$BIN" mesh "$input" --size "$size" "${opt[@]}" --threads "$THREADS" \
      -o "$work/out.msh" --report "$report" > "$work/log" 2>&1; then
      echo "| $name | $m | failed: $(grep -m1 -v '^note' "$work/log") | | | | | |"
      status=1
      continue
    fi
    $PY - "$report" "$work/${name}_none.json" "$name" "$m" "$MAX_DROP" << 'EOF' || status=1
import json, sys
r = json.load(open(sys.argv[1]))["mesh"]
off = json.load(open(sys.argv[1]))["fidelity"]["boundary_vertices_off_input"]
b = json.load(open(sys.argv[2]))["mesh"]
vs = "" if sys.argv[4] == "none" else \
    f"{r['sj_min'] - b['sj_min']:+.3f}, ×{r['singularities'] / b['singularities']:.3f}"
print(f"| {sys.argv[3]} | {sys.argv[4]} | {r['n_quads']} | {r['sj_min']:.4f} | {r['sj_mean']:.4f} "
      f"| {r['singularities']} | {off} | {vs} |")
if sys.argv[5] and sys.argv[4] != "none" and r["sj_min"] < b["sj_min"] - float(sys.argv[5]):
    sys.exit(f"{sys.argv[3]} -k {sys.argv[4]}: SJ min {r['sj_min']:.4f} more than "
             f"{sys.argv[5]} below the sequential mesh's {b['sj_min']:.4f}")
EOF
  done
done
exit $status
