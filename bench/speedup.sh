#!/usr/bin/env bash
# Thread speedup and stage shares of `paraquad mesh` (issue 6): for each thread count, the
# best of REPEAT runs (by total time; the machine is shared), one Markdown row each with
# every stage of timing_s, peak RSS and the quad count, then the speedups and the share of
# partition (CVT + partition) + merge + relaxation. Run from the repository root:
#   bash bench/speedup.sh [INPUT] [K]    (default: builtin:key:20000 64)
#   BIN=build/release/paraquad  THREADS="1 2"  REPEAT=2  EXTRA=""
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/release/paraquad}
INPUT=${1:-builtin:key:20000}
K=${2:-64}
THREADS=${THREADS:-"1 2"}
REPEAT=${REPEAT:-2}
EXTRA=${EXTRA:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for t in $THREADS; do
  for r in $(seq "$REPEAT"); do
    # shellcheck disable=SC2086
    "$BIN" mesh "$INPUT" -k "$K" --threads "$t" $EXTRA --report "$tmp/t${t}_r${r}.json"
  done
done
/usr/bin/python3 - "$tmp" "$INPUT" "$K" $THREADS <<'PY'
import glob, json, sys
tmp, inp, k, threads = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
best = {}
for t in threads:
    runs = [json.load(open(f)) for f in glob.glob(f"{tmp}/t{t}_r*.json")]
    best[t] = min(runs, key=lambda r: r["timing_s"]["total"])
cols = ["cvt", "partition", "subregions", "mesh", "merge", "relax", "quality", "write", "total"]
print(f"`{inp} -k {k}`, best of the runs per thread count:\n")
print("| threads | " + " | ".join(f"{c} s" for c in cols) + " | peak RSS MB | B/quad | quads | mesh Σ part s |")
print("|---" * (len(cols) + 5) + "|")
for t, r in best.items():
    s = r["timing_s"]; q = r["mesh"]["n_quads"]
    parts = sum(p["mesh_s"] for p in r["per_part"])
    print(f"| {t} | " + " | ".join(f"{s.get(c, 0):.2f}" for c in cols) +
          f" | {r['peak_rss_mb']:.0f} | {r['peak_rss_mb'] * 2**20 / q:.0f} | {q} | {parts:.1f} |")
t0 = threads[0]
for t in threads[1:]:
    a, b = best[t0]["timing_s"], best[t]["timing_s"]
    print(f"\nspeedup {t0} -> {t} threads: total x{a['total'] / b['total']:.2f}, "
          f"mesh x{a['mesh'] / b['mesh']:.2f}, relax x{a['relax'] / max(b['relax'], 1e-9):.2f}")
for t, r in best.items():
    s = r["timing_s"]
    over = s.get("cvt", 0) + s.get("partition", 0) + s.get("merge", 0) + s.get("relax", 0)
    print(f"threads {t}: partition + merge + relax {over:.2f} s of {s['total']:.2f} s "
          f"({100 * over / s['total']:.1f} %)")
PY
