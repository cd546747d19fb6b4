#!/usr/bin/env bash
# Graded meshes (issue 20): the Gulf of Mexico graded from HMIN at the coast to HMAX
# offshore (distance + feature size, gradation 0.2), sequential and partitioned, against
# the quad count of a uniform mesh at HMIN. Run from the repository root:
#   bash bench/graded.sh                 (HMIN=200 HMAX=10000 KS="64" THREADS=2)
#   KEEP=DIR keeps the reports, meshes and pictures (size field, mesh, a zoom)
set -euo pipefail
cd "$(dirname "$0")/.."
source bench/bench_lib.sh
BIN=${BIN:-build/release/paraquad}
INPUT=${INPUT:-data/gulf_of_mexico.poly.gz}
HMIN=${HMIN:-200}
HMAX=${HMAX:-10000}
KS=${KS:-64}
THREADS=${THREADS:-2}
bench_workdir
echo "commit $(git rev-parse --short HEAD), $(date -u +%FT%TZ), $INPUT, h $HMIN to $HMAX, threads $THREADS"
echo
echo "| method | k | quads | estimated | SJ mean / min | singular | edge/h p5 / p50 / p95 | in [0.7, 1.4] | R_W area / est. / quads | field s | mesh s | total s | quads/s (mesh) | quads/s/core (total) | peak MiB |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for k in none $KS; do
  if [[ $k == none ]]; then args=(--method none); else args=(-k "$k"); fi
  out=$work/graded_$k
  if ! timed "$out" "$BIN" mesh "$INPUT" "${args[@]}" --size-min "$HMIN" --size-max "$HMAX" \
      --threads "$THREADS" --report "$out.json" -o "$out.msh" \
      --picture-size-field "$work/field.png" --picture "$out.png"; then
    echo "| $k | failed: $(tail -c 200 "$out.err" | tr '\n' ' ') |"
    continue
  fi
  /usr/bin/python3 - "$out.json" "$k" "$THREADS" "$RSS" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); q = r["mesh"]; t = r["timing_s"]; s = r["sizing"]
k = sys.argv[2]; threads = int(sys.argv[3]); rss = int(sys.argv[4]) / 1024
e = s.get("edge_size_ratio", {})
p = r.get("partition", {})
rw = (f"{p['R_W']:.2f} / {p.get('R_W_estimated_quads') or float('nan'):.3f} / "
      f"{p.get('R_W_quads') or float('nan'):.3f}") if p else "–"
print(f"| {'none' if k == 'none' else 'cvt-gp'} | {'1' if k == 'none' else k} | {q['n_quads']} | "
      f"{s['estimated_quads']:.0f} | {q['sj_mean']:.4f} / {q['sj_min']:.3f} | {q['singularities']} | "
      f"{e.get('p5', 0):.2f} / {e.get('p50', 0):.2f} / {e.get('p95', 0):.2f} | "
      f"{100 * e.get('share_in_0.7_1.4', 0):.1f} % | {rw} | {t.get('size_field', 0):.1f} | "
      f"{t['mesh']:.1f} | {t['total']:.1f} | {q['n_quads'] / t['mesh']:.0f} | "
      f"{q['n_quads'] / t['total'] / threads:.0f} | {rss:.0f} |")
PY
done
# A uniform mesh at HMIN, estimated only (--max-quads 1 refuses at once, printing the count).
"$BIN" mesh "$INPUT" --method none --size "$HMIN" --max-quads 1 2> "$work/uniform.err" || true
echo
echo "Uniform at h = $HMIN: $(grep -o 'about [0-9.e+]* quads' "$work/uniform.err" | head -1) (estimated, not meshed)."
