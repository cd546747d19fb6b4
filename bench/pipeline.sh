#!/usr/bin/env bash
# The pipeline comparison (issue 6's Table 3/4 analogue): mesh quality and stage times of
# `paraquad mesh` for each input, method and k. Run from the repository root:
#   bash bench/pipeline.sh [INPUTS...]    (default: builtin:key builtin:pipe)
#   KS="16 64"  METHODS="none cvt metis cvt-gp"  THREADS=2  EXTRA=""  BIN=build/release/paraquad
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/release/paraquad}
KS=${KS:-"16 64"}
METHODS=${METHODS:-"none cvt metis cvt-gp"}
THREADS=${THREADS:-2}
EXTRA=${EXTRA:-}
inputs=("$@")
((${#inputs[@]})) || inputs=(builtin:key builtin:pipe)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| input | method | k | threads | quads | SJ mean / std / min | singular | fallback | partition s | mesh s | merge s | relax s | total s |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for input in "${inputs[@]}"; do
  for m in $METHODS; do
    for k in $KS; do
      [[ $m == none && $k != "${KS%% *}" ]] && continue
      # shellcheck disable=SC2086
      if ! "$BIN" mesh "$input" --method "$m" -k "$k" --threads "$THREADS" $EXTRA --report "$tmp/r.json" 2>"$tmp/err"; then
        echo "| $input | $m | $k | $THREADS | failed: $(tail -c 160 "$tmp/err" | tr '\n' ' ') |"
        continue
      fi
      /usr/bin/python3 - "$tmp/r.json" "$input" "$m" "$k" "$THREADS" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); q = r["mesh"]; t = r["timing_s"]
k = sys.argv[4] if sys.argv[3] != "none" else "1"
part = t.get("cvt", 0) + t.get("partition", 0)
print(f"| {sys.argv[2]} | {sys.argv[3]} | {k} | {sys.argv[5]} | {q['n_quads']} | "
      f"{q['sj_mean']:.4f} / {q['sj_std']:.4f} / {q['sj_min']:.3f} | {q['singularities']} | "
      f"{q['fallback_fronts']} | {part:.2f} | {t['mesh']:.2f} | {t.get('merge', 0):.2f} | "
      f"{t.get('relax', 0):.2f} | {t['total']:.2f} |")
PY
    done
  done
done
