#!/usr/bin/env bash
# Seamless partitions (issue 25): interior singular vertices, SJ mean and min, quads and
# meshing time of the partitioned mesh without and with --seamless, against the sequential
# mesh of the same region, for k = 16, 64, 256. Prints a markdown table. Run from the
# repository root:
#   bash bench/seamless.sh            (BIN=build/release/paraquad, THREADS=2, KS="16 64 256",
#                                      REGIONS="key pipe gulf2000 gulf400")
set -uo pipefail
cd "$(dirname "$0")/.."
source bench/bench_lib.sh
BIN=${BIN:-build/release/paraquad}
THREADS=${THREADS:-2}
KS=${KS:-16 64 256}
REGIONS=${REGIONS:-key pipe gulf2000 gulf400}
PY=/usr/bin/python3
bench_workdir

# input_of NAME: the input and size options of a region name.
input_of() {
  case $1 in
    key) echo "builtin:key" ;;
    pipe) echo "builtin:pipe" ;;
    gulf2000) echo "data/gulf_of_mexico.poly.gz --size 2000" ;;
    gulf400) echo "data/gulf_of_mexico.poly.gz --size 400" ;;
    *) echo "bench/seamless.sh: unknown region $1" >&2; return 1 ;;
  esac
}

# run NAME LABEL ARGS...: meshes and prints one table row.
run() {
  local name=$1 label=$2
  shift 2
  local out=$work/$name.$label
  # shellcheck disable=SC2046  # input_of: the input and its options, word-split on purpose
  if ! timed "$out" "$BIN" mesh $(input_of "$name") "$@" --threads "$THREADS" \
      --report "$out.json" -o "$out.msh"; then
    echo "| $name | $label | failed (exit status; see $out.err) | | | | | | |"
    return
  fi
  "$PY" - "$out.json" "$name" "$label" "$WALL" "${seq_sing:-}" "${seq_mean:-}" "${seq_min:-}" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
m = r["mesh"]
name, label, wall = sys.argv[2], sys.argv[3], float(sys.argv[4])
seq = [float(x) if x else None for x in sys.argv[5:8]]
sing, mean, mn = m["singularities"], m["sj_mean"], m["sj_min"]
ratio = f"×{sing / seq[0]:.2f}" if seq[0] else ""
dmean = f"{mean - seq[1]:+.4f}" if seq[1] is not None else ""
dmin = f"{mn - seq[2]:+.3f}" if seq[2] is not None else ""
t = r["timing_s"].get("mesh", 0.0)
laid = r.get("pipeline", {}).get("lattice_separator_curves")
curves = r.get("pipeline", {}).get("separator_curves")
laid_s = f"{laid}/{curves}" if laid is not None else ""
print(f"| {name} | {label} | {m['n_quads']:,} | {sing:,} {ratio} | {m['singularities_boundary']} | "
      f"{mean:.4f} ({dmean}) | {mn:.3f} ({dmin}) | {t:.2f} / {wall:.2f} | {laid_s} | "
      f"{'yes' if m['valid'] else 'NO'} |".replace(",", " "))
EOF
}

echo "Binary $BIN ($(git rev-parse --short HEAD 2> /dev/null)), threads $THREADS, $(date -u +%FT%TZ)"
echo
echo "| region | method | quads | interior singular (× sequential) | boundary singular | SJ mean (− seq.) | SJ min (− seq.) | mesh / wall s | laid separators | valid |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for name in $REGIONS; do
  seq_sing= seq_mean= seq_min=
  run "$name" sequential --method none
  read -r seq_sing seq_mean seq_min < <("$PY" -c 'import json, sys
m = json.load(open(sys.argv[1]))["mesh"]
print(m["singularities"], m["sj_mean"], m["sj_min"])' "$work/$name.sequential.json")
  for k in $KS; do
    run "$name" "k$k" -k "$k"
    run "$name" "k$k-seamless" -k "$k" --seamless
  done
done
