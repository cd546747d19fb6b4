#!/usr/bin/env bash
# Amdahl table (issue 24): one job run PAIRS times at --threads 1 and --threads 2,
# alternately; per stage of the report's timing_s: the median wall time at 1 and 2 threads,
# the CPU seconds (cpu_s, where the binary reports them), the speedup S = wall1 / wall2 and
# the serial fraction f = 2 / S − 1 (Amdahl's law on 2 cores: 0 fully parallel, 1 serial),
# and each stage's share of the 2-thread wall time.
# Usage: BIN=build/release/paraquad PAIRS=3 bash bench/amdahl.sh mesh builtin:key:20000 -k 64
set -euo pipefail
bin=${BIN:-build/release/paraquad} pairs=${PAIRS:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for i in $(seq 1 "$pairs"); do
  for t in 1 2; do
    "$bin" "$@" --threads "$t" --report "$work/r$t.$i.json" >/dev/null 2>&1
  done
done
/usr/bin/python3 - "$work" "$pairs" <<'PY'
import json, statistics, sys
work, pairs = sys.argv[1], int(sys.argv[2])
runs = {t: [json.load(open(f"{work}/r{t}.{i}.json")) for i in range(1, pairs + 1)] for t in (1, 2)}
def med(t, block, stage):
    v = [r.get(block, {}).get(stage) for r in runs[t]]
    v = [x for x in v if x is not None]
    return statistics.median(v) if v else float("nan")
stages = list(runs[2][0]["timing_s"])
stages = [s for s in stages if s != "total"] + ["total"]
total2 = med(2, "timing_s", "total")
print(f"{'stage':12s} {'wall 1t':>8s} {'wall 2t':>8s} {'cpu 2t':>8s} {'S':>6s} {'f':>6s} {'share':>6s}")
for s in stages:
    w1, w2, c2 = med(1, "timing_s", s), med(2, "timing_s", s), med(2, "cpu_s", s)
    if w2 < 0.005 and s != "total":
        continue
    S = w1 / w2 if w2 > 0 else float("nan")
    print(f"{s:12s} {w1:8.3f} {w2:8.3f} {c2:8.3f} {S:6.2f} {2 / S - 1:6.2f} {w2 / total2:6.1%}")
q = runs[2][0]["mesh"]["n_quads"] if "mesh" in runs[2][0] else 0
print(f"(medians of {pairs} pairs; {q} quads; stages under 5 ms at 2 threads left out)")
PY
