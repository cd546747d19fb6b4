#!/usr/bin/env bash
# Do two cores slow each other on this machine? The thread speedup (bench/speedup.sh) is
# bounded by how much two single-threaded meshers slow each other when they run at once,
# whatever paraquad's threading does. This runs one single-threaded `paraquad mesh` alone,
# then two identical ones as separate processes at the same time, and prints the CPU
# seconds of each (user + sys): equal figures mean the cores are independent; more CPU
# seconds side by side mean shared caches, memory bandwidth or the hypervisor. Run from the
# repository root:
#   bash bench/contention.sh [INPUT]     (default: builtin:key:4000)
#   BIN=build/release/paraquad  REPEAT=3
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/release/paraquad}
INPUT=${1:-builtin:key:4000}
REPEAT=${REPEAT:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() {  # label -> one "user+sys" figure
  /usr/bin/time -f "%U %S %e" -o "$tmp/$1" "$BIN" mesh "$INPUT" --method none --threads 1 \
    -o "$tmp/$1.msh" > /dev/null 2>&1
}
echo "| run | alone: CPU s (wall s) | side by side: CPU s (wall s), both processes |"
echo "|---|---|---|"
for r in $(seq "$REPEAT"); do
  run alone
  run a & run b &
  wait
  fig() { awk '{printf "%.2f (%.2f)", $1 + $2, $3}' "$tmp/$1"; }
  echo "| $r | $(fig alone) | $(fig a), $(fig b) |"
done
