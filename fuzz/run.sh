#!/usr/bin/env bash
# Runs every libFuzzer harness of build/fuzz for SECONDS each, one after the other, each on
# a fresh copy of its seed corpus (fuzz/corpus/NAME → out/fuzz/NAME/corpus: the seeds in
# the repository stay as they are; merge new inputs back by hand when they are worth it).
# Exits non-zero when any harness left a finding (crash, sanitizer report, leak, timeout,
# out-of-memory) in out/fuzz/NAME/artifacts, or when a harness is missing.
#
# Usage: fuzz/run.sh SECONDS [NAME...]   (build first: `make fuzz` does both)
#   FUZZ_BUILD   build directory (build/fuzz)      FUZZ_TIMEOUT  seconds per input (10)
#   FUZZ_RSS_MB  memory limit, MB (2048)           FUZZ_OUT      output folder (out/fuzz)
#
# Fork mode (-fork=1 with -ignore_*): a finding is saved and the run goes on, so that one
# known finding does not stop a long run from looking for others; the figures printed are
# the parent's (executions, cov, ft, corpus) over all jobs.
set -uo pipefail
cd "$(dirname "$0")/.."
seconds=${1:?usage: fuzz/run.sh SECONDS [NAME...]}
shift
build=${FUZZ_BUILD:-build/fuzz}
out=${FUZZ_OUT:-out/fuzz}
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(poly msh geojson validate geometry)

status=0
for name in "${names[@]}"; do
  bin="$build/fuzz/fuzz_$name"
  if [ ! -x "$bin" ]; then
    echo "fuzz/run.sh: $bin is missing (build the fuzz preset: make fuzz)" >&2
    status=1
    continue
  fi
  dir="$out/$name"
  rm -rf "$dir"
  mkdir -p "$dir/corpus" "$dir/artifacts"
  cp fuzz/corpus/"$name"/* "$dir/corpus/"
  seeds=$(ls "$dir/corpus" | wc -l)
  echo "== fuzz_$name: $seeds seeds, $seconds s"
  # halt_on_error: ubsan's reports abort like asan's (the preset also builds with
  # -fno-sanitize-recover=undefined); the LSan suppressions are explained in fuzz/lsan.supp.
  ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1}" \
  UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}" \
  LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp}" \
    "$bin" "$dir/corpus" -max_total_time="$seconds" -rss_limit_mb="${FUZZ_RSS_MB:-2048}" \
    -timeout="${FUZZ_TIMEOUT:-10}" -fork=1 -ignore_crashes=1 -ignore_ooms=1 \
    -ignore_timeouts=1 -artifact_prefix="$dir/artifacts/" -print_final_stats=1 \
    >"$dir/log" 2>&1
  rc=$?
  # The last status line of the fork parent: "#N: cov: C ft: F corp: K exec/s: E ...".
  grep -E '^#[0-9]+: cov:' "$dir/log" | tail -1
  findings=$(find "$dir/artifacts" -type f | wc -l)
  echo "   corpus now $(ls "$dir/corpus" | wc -l) inputs, findings: $findings, libFuzzer exit $rc"
  if [ "$findings" -gt 0 ]; then
    find "$dir/artifacts" -type f | head -5 | sed 's/^/   finding: /'
    # The reasons (NEW_FUNC lines are libFuzzer's coverage notes, not findings).
    grep -v NEW_FUNC "$dir/log" |
      grep -m3 -E '==paraquad-fuzz==|ERROR: (Address|Leak)Sanitizer|runtime error:|ALARM|out-of-memory' |
      sed 's/^/   /'
    status=1
  elif [ "$rc" -ne 0 ]; then
    echo "   (no artifact, but libFuzzer failed: see $dir/log)"
    status=1
  fi
done
exit $status
