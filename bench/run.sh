#!/usr/bin/env bash
# Benchmarks for bench/RESULTS.md: the Google Benchmark binaries and whole-command timings
# of `paraquad info` on the bundled Gulf of Mexico. Run from the repository root
# (`make bench` or `bash bench/run.sh`). Builds nothing beyond `cmake --build --preset release`.
#   REPS=5       Google Benchmark repetitions (median/mean/stddev reported); REPS=1 for one run
#   MIN_TIME=1   --benchmark_min_time for bench_render (seconds; Google Benchmark 1.7.x syntax,
#                1.8+ wants e.g. MIN_TIME=1s)
set -euo pipefail
cd "$(dirname "$0")/.."

REPS=${REPS:-5}
MIN_TIME=${MIN_TIME:-1}
BUILD=build/release

echo "== machine"
date -u '+%Y-%m-%dT%H:%M:%SZ'
echo "commit     $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
echo "nproc      $(nproc)"
lscpu | grep 'Model name' || true
uptime

echo "== build"
[[ -f $BUILD/CMakeCache.txt ]] || cmake --preset release >/dev/null
cmake --build --preset release

gb_args=()
if ((REPS > 1)); then
  gb_args=(--benchmark_repetitions="$REPS" --benchmark_report_aggregates_only=true)
fi

echo "== $BUILD/bench/bench_region ${gb_args[*]}"
"$BUILD/bench/bench_region" "${gb_args[@]}"

echo "== $BUILD/bench/bench_render --benchmark_min_time=$MIN_TIME ${gb_args[*]}"
"$BUILD/bench/bench_render" --benchmark_min_time="$MIN_TIME" "${gb_args[@]}"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# /usr/bin/time -v on one command; prints wall time, CPU times, peak RSS and exit status.
timed() {
  echo "\$ /usr/bin/time -v $*"
  /usr/bin/time -v "$@" >"$tmp/stdout" 2>"$tmp/time" || { cat "$tmp/time" >&2; return 1; }
  grep -E 'Elapsed \(wall clock\)|User time|System time|Maximum resident set size|Exit status' \
    "$tmp/time" | sed 's/^[[:space:]]*/  /'
}

echo "== whole commands"
for fmt in geojson poly; do
  input=data/gulf_of_mexico.$fmt.gz
  timed "$BUILD/paraquad" info "$input"
  timed "$BUILD/paraquad" info "$input" --report "$tmp/r.json"
  python3 - "$tmp/r.json" <<'EOF'
import json, sys
t = json.load(open(sys.argv[1]))["timing_s"]
print(f"  report timing_s: read {t['read']:.3f} s, validate {t['validate']:.3f} s, total {t['total']:.3f} s")
EOF
done
