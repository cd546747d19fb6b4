#!/usr/bin/env bash
# The partition comparison (issue 5's Table 2 analogue): for each input, k and method, the
# report's R_W, R_C, δθ (mean/std), N_C, connected and time. Run from the repository root:
#   bash bench/partition.sh [INPUTS...]     (default: builtin:key builtin:pipe)
#   KS="16 32 128 1024"  METHODS="cvt metis cvt-gp cvt-gp:0.5"  EXTRA="--imbalance 0.05"
# A method "cvt-gp:L" is cvt-gp with --angle-weight L.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/release/paraquad}
KS=${KS:-"16 32 128 1024"}
METHODS=${METHODS:-"cvt metis cvt-gp cvt-gp:0.5"}
EXTRA=${EXTRA:-}
inputs=("$@")
((${#inputs[@]})) || inputs=(builtin:key builtin:pipe)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| input | k | method | R_W | R_C | δθ mean | δθ std | N_C | connected | time s |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for input in "${inputs[@]}"; do
  for k in $KS; do
    for m in $METHODS; do
      method=${m%%:*}
      args=(--method "$method" -k "$k")
      [[ $m == *:* ]] && args+=(--angle-weight "${m#*:}")
      # shellcheck disable=SC2086
      if ! "$BIN" partition "$input" "${args[@]}" $EXTRA --report "$tmp/r.json" 2>"$tmp/err"; then
        echo "| $input | $k | $m | failed: $(head -c 120 "$tmp/err") |"
        continue
      fi
      /usr/bin/python3 - "$tmp/r.json" "$input" "$k" "$m" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); p = r["partition"]; t = r["timing_s"]
rw = p["R_W"] if p["R_W"] is not None else float("inf")
print(f"| {sys.argv[2]} | {sys.argv[3]} | {sys.argv[4]} | {rw:.3f} | {p['R_C']:.4g} | "
      f"{p['delta_theta']:.3f} | {p['delta_theta_std']:.3f} | {p['N_C']} | {p['connected']} | "
      f"{t['cvt'] + t['partition']:.2f} |")
PY
    done
  done
done
