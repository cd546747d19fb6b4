#!/usr/bin/env bash
# How fast is each core, alone and with the other busy? The thread speedup
# (bench/speedup.sh) is bounded by the cores themselves, whatever paraquad's threading does:
# with two cores of speeds s0 ≥ s1, perfectly parallel work speeds up by at most
# 1 + s1 / s0. This runs one single-threaded `paraquad mesh` pinned to each core alone
# (taskset), then one pinned to each core at the same time, and prints the CPU seconds
# (user + sys) and wall seconds of every run. Run from the repository root:
#   bash bench/contention.sh [INPUT]     (default: builtin:key:4000)
#   BIN=build/release/paraquad  REPEAT=3
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/release/paraquad}
INPUT=${1:-builtin:key:4000}
REPEAT=${REPEAT:-3}
cores=$(nproc)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() {  # core label
  /usr/bin/time -f "%U %S %e" -o "$tmp/$2" taskset -c "$1" "$BIN" mesh "$INPUT" --method none \
    --threads 1 -o "$tmp/$2.msh" > /dev/null 2>&1
}
fig() { awk '{printf "%.2f (%.2f)", $1 + $2, $3}' "$tmp/$1"; }
header="| run |"
for c in $(seq 0 $((cores - 1))); do header+=" core $c alone |"; done
for c in $(seq 0 $((cores - 1))); do header+=" core $c, all busy |"; done
echo "$header  (CPU s (wall s))"
echo "|---$(printf '|---%.0s' $(seq 1 $((2 * cores))))|"
for r in $(seq "$REPEAT"); do
  line="| $r |"
  for c in $(seq 0 $((cores - 1))); do
    run "$c" "alone$c"
    line+=" $(fig "alone$c") |"
  done
  for c in $(seq 0 $((cores - 1))); do run "$c" "busy$c" & done
  wait
  for c in $(seq 0 $((cores - 1))); do line+=" $(fig "busy$c") |"; done
  echo "$line"
done
