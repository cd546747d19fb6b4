#!/usr/bin/env bash
# The random coast sweep (issue 21, item 3): COUNT coast-like regions from bench/coast_gen.py
# (seeds SEED0, SEED0 + 1, ...), each meshed sequentially (--method none) and partitioned
# (-k 16, -k 64) at the size the generator gives it, every mesh checked by the independent
# checker (tests/tools/check.py --region REGION; the area change against the input must be
# the one the report's fidelity block states). A run is valid (exit 0
# and the checker says valid), refused (exit 2, the message's first line recorded) or
# failed (any other exit status, a timeout, or a mesh the checker rejects). Prints a
# markdown table per method and every failure; exits 1 when any run failed. Run from the
# repository root:
#   COUNT=100 SEED0=1 bash bench/sweep.sh     (BIN=build/release/paraquad, METHODS="none 16 64",
#                                             TIMEOUT=120 s a run, THREADS=2, MESH_ARGS="")
#   SEEDS="82 109" sweeps the seeds listed instead (replaying findings)
#   UNTIL=TIME (any date -d time) starts no region after TIME: the tables cover those done
#   KEEP=DIR keeps every failing or refused region with its logs (for a replay: the
#   region, the command line in DIR/*.cmd, its stderr and the checker's JSON)
set -uo pipefail
cd "$(dirname "$0")/.."
source bench/bench_lib.sh
BIN=${BIN:-build/release/paraquad}
COUNT=${COUNT:-100}
SEED0=${SEED0:-1}
METHODS=${METHODS:-none 16 64}
TIMEOUT=${TIMEOUT:-120}
THREADS=${THREADS:-2}
MESH_ARGS=${MESH_ARGS:-}
UNTIL=${UNTIL:-}
[[ -n $UNTIL ]] && until_s=$(date -u -d "$UNTIL" +%s)
PY=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[[ -n ${KEEP:-} ]] && mkdir -p "$KEEP"
runs=$work/runs.tsv
: > "$runs"

# keep SEED TAG: the region and the run's files into $KEEP (when set).
keep() {
  [[ -n ${KEEP:-} ]] || return 0
  cp "$work/coast_$1.geojson" "$KEEP/" 2> /dev/null || true
  local ext
  for ext in err check.json cmd; do
    [[ -f $work/run.$ext ]] && sed "s#$work/##g" "$work/run.$ext" > "$KEEP/coast_$1_$2.$ext"
  done
  [[ -s $work/gen.err ]] && cp "$work/gen.err" "$KEEP/coast_$1_gen.err"
  return 0
}

# first_line FILE: the first line of FILE that is not a note (paraquad prints its notes
# first), with the next line when it ends in a colon.
first_line() {
  local line
  line=$(grep -v -m 1 -e '^note: ' -e '^ *$' "$1" 2> /dev/null) || line=$(head -n 1 "$1")
  # "subregions could not be meshed:" names the part on the next line
  [[ $line == *: ]] && line="$line $(grep -A 1 -F -m 1 -e "$line" "$1" | sed -n '2s/^ *//p')"
  line=${line//$work\//}
  printf '%s' "${line:0:400}" | tr '\t' ' '
}

# SEEDS="S1 S2 ..." sweeps those seeds instead of COUNT from SEED0 (the replays of findings).
if [[ -n ${SEEDS:-} ]]; then
  read -r -a seed_list <<< "$SEEDS"
  COUNT=${#seed_list[@]}
fi
echo "commit $(git rev-parse --short HEAD), $(date -u +%FT%TZ), $COUNT regions from seed ${SEEDS:-$SEED0}," \
  "methods: $METHODS, threads $THREADS, timeout $TIMEOUT s, binary $BIN" >&2
done_count=0
for ((i = 0; i < COUNT; i++)); do
  if [[ -n $UNTIL ]] && (($(date -u +%s) >= until_s)); then
    echo "UNTIL $UNTIL reached: $i of $COUNT regions done" >&2
    break
  fi
  done_count=$((i + 1))
  if [[ -n ${SEEDS:-} ]]; then seed=${seed_list[i]}; else seed=$((SEED0 + i)); fi
  region=$work/coast_$seed.geojson
  rm -f "$work"/run.* "$work/gen.err"
  if ! "$PY" bench/coast_gen.py "$seed" "$region" 2> "$work/gen.err"; then
    printf '%s\tgenerator\tfailed\t1\t0\t\t\t\tthe generator failed: %s\n' "$seed" \
      "$(first_line "$work/gen.err")" >> "$runs"
    keep "$seed" gen
    continue
  fi
  read -r size islands < <("$PY" -c 'import json, sys
p = json.load(open(sys.argv[1]))["features"][0]["properties"]
print(p["size"], p["islands"])' "$region")
  for m in $METHODS; do
    if [[ $m == none ]]; then args=(--method none); else args=(-k "$m"); fi
    out=$work/run
    rm -f "$out".*
    # shellcheck disable=SC2086  # MESH_ARGS: extra options, word-split on purpose
    cmd=("$BIN" mesh "$region" "${args[@]}" --size "$size" --threads "$THREADS" $MESH_ARGS
         --report "$out.json" -o "$out.msh")
    printf '%q ' "${cmd[@]}" > "$out.cmd"
    status=0
    timed "$out" timeout -k 10 "$TIMEOUT" "${cmd[@]}" || status=$?
    [[ -s $out.err ]] || echo "(no message)" > "$out.err"
    cls= msg= sj= quads= haus=
    if ((status == 0)); then
      # The checker's Hausdorff distance sampled at spacing h (--size 16 h): the full
      # default (h/16 on every segment) is what takes time here, and it is not a
      # validity criterion; the verdict is the same.
      cstatus=0
      # The area against the input is not a validity test here (resampling a fractal
      # coast at h cuts or adds area; the report's fidelity block states it): it must
      # equal what the report says, so that no change is silent.
      "$PY" tests/tools/check.py mesh "$out.msh" --region "$region" --area-rtol 1 \
        --size "$(echo "16 * $size" | bc)" > "$out.check.json" 2> "$out.check.err" || cstatus=$?
      read -r sj quads haus reason < <("$PY" -c 'import json, sys
try:
    c = json.load(open(sys.argv[1]))
except Exception as e:
    print("nan 0 nan the checker printed no JSON:", e); sys.exit()
f = c.get("fidelity", {})
problems = c.get("problems", [])
try:
    said = json.load(open(sys.argv[2]))["fidelity"]["area_relative_difference"]
    seen = c["area_rel_diff"]
    said = abs(said)  # the report signs it (mesh - input), the checker does not
    if abs(said - seen) > 1e-6 * max(said, seen) + 1e-9:
        problems.append(f"area change {seen:.3g} (checker) but {said:.3g} in the report")
except Exception as e:
    problems.append(f"no fidelity area in the report ({e})")
print(c.get("sj_min", "nan"), c.get("n_quads", 0), f.get("hausdorff", "nan"),
      "; ".join(problems) or c.get("error", ""))' "$out.check.json" "$out.json")
      [[ -n $reason && $cstatus == 0 ]] && cstatus=1
      if ((cstatus == 0)); then
        cls=valid
      else
        cls=failed
        note=$(grep -m 1 '^note: the mesh changes the region' "$out.err" | cut -c 7-200)
        msg="checker (exit $cstatus): $reason${note:+ — paraquad: $note}"
      fi
    elif ((status == 2)) && grep -q -v -e '^note: ' -e '^(no message)$' "$out.err"; then
      cls=refused
      msg=$(first_line "$out.err")
    elif ((status == 124 || status == 137)); then
      cls=failed
      msg="timeout after $TIMEOUT s"
    else
      cls=failed
      msg=$(first_line "$out.err")
    fi
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$seed" "$m" "$cls" "$status" "$WALL" \
      "$sj" "$quads" "$haus" "$size" "$msg" "$islands" >> "$runs"
    [[ $cls == valid ]] || keep "$seed" "$m"
    printf '%s %s: %s %s s%s%s\n' "$seed" "$m" "$cls" "$WALL" "${sj:+, SJ min $sj}" \
      "${msg:+ ($msg)}" >&2
  done
done

"$PY" - "$runs" "$done_count" "$SEED0" "$METHODS" "${SEEDS:-}" <<'PY'
import statistics, sys
rows = [ln.rstrip("\n").split("\t") for ln in open(sys.argv[1]) if ln.strip()]
count, seed0, methods = int(sys.argv[2]), int(sys.argv[3]), sys.argv[4].split()
listed = sys.argv[5].split()
fnum = lambda s: float(s) if s not in ("", "nan") else float("nan")
if listed:
    print(f"Seeds {' '.join(listed[:count])}.\n")
else:
    print(f"Seeds {seed0} to {seed0 + count - 1}.\n")
print("| method | regions | valid | refused | failed | time median / max s | quads median / max | worst SJ min | Hausdorff/h max |")
print("|---|---|---|---|---|---|---|---|---|")
gen = [r for r in rows if r[1] == "generator"]
for m in methods:
    rs = [r for r in rows if r[1] == m]
    n = {c: sum(1 for r in rs if r[2] == c) for c in ("valid", "refused", "failed")}
    t = [fnum(r[4]) for r in rs if r[2] != "failed" or not r[9].startswith("timeout")]
    ok = [r for r in rs if r[2] == "valid"]
    sj = min((fnum(r[5]) for r in ok), default=float("nan"))
    q = [int(r[6]) for r in ok]
    hh = max((fnum(r[7]) / fnum(r[8]) for r in ok), default=float("nan"))
    name = "none (sequential)" if m == "none" else f"cvt-gp -k {m}"
    print(f"| {name} | {len(rs)} | {n['valid']} | {n['refused']} | {n['failed']} | "
          f"{statistics.median(t) if t else float('nan'):.2f} / {max(t, default=float('nan')):.2f} | "
          f"{statistics.median(q) if q else 0:.0f} / {max(q, default=0)} | {sj:.3f} | {hh:.3g} |")
if gen:
    print(f"\nThe generator failed on {len(gen)} seeds: {', '.join(r[0] for r in gen)}.")
bad = [r for r in rows if r[2] == "failed"]
print(f"\nFailures ({len(bad)}):" if bad else "\nFailures: none.")
for r in bad:
    print(f"- seed {r[0]}, {r[1]}, exit {r[3]}: {r[9]}")
ref = [r for r in rows if r[2] == "refused"]
print(f"\nRefusals ({len(ref)}):" if ref else "\nRefusals: none.")
for r in ref:
    print(f"- seed {r[0]}, {r[1]}: {r[9]}")
sys.exit(1 if bad else 0)
PY
