#!/usr/bin/env bash
# Regenerates every headline figure of the README in one run on one machine (issue 19, item 6):
# paraquad and Gmsh 4.8 on the same prepared boundary at the same quad count, one thread
# each, run alternately so that both see the same load, and paraquad alone where Gmsh is
# too slow for the mode. Prints a Markdown section (to stdout, or to $OUT) ready to paste
# into bench/RESULTS.md: the command, the commit, the machine, a table of every figure for
# both meshers, and a table of the ratios, whichever side each favours.
#
#   bash bench/headline.sh                 quick mode (about 5-15 minutes on 2 cores)
#   FULL=1 bash bench/headline.sh          the large cases, with a timeout per Gmsh run
#                                          (several hours: Gmsh took 1 000-8 000 s a case)
#
# A pair NAME=INPUT[@H] (PAIRS) is made as follows:
#   1. paraquad prepares INPUT's boundary at size H (default: the input's mean segment), by
#      meshing it (`paraquad mesh INPUT --method none [--size H]`); the boundary of that mesh
#      is the prepared boundary (bench/mesh_boundary_poly.py).
#   2. Gmsh meshes that boundary, every vertex of it, at size H (bench/gmsh_geo.py --whole
#      --gmsh-defaults): Mesh.Algorithm 8 (frontal-Delaunay for quads), RecombineAll 1,
#      RecombinationAlgorithm 3 (blossom, full-quad: the mesh is split once, halving every
#      edge), one thread (`-nt 1`), every other option at Gmsh's default, then with each
#      setting of GMSH_SETTINGS (named as a non-default setting in its row). Its edges end
#      at H/2. Debian's Gmsh 4.8.4 crashes (signal 11) in algorithm 8 with its default
#      Mesh.CrossFieldClosestPoint = 1, even on a unit square: the defaults row then says
#      so, and the measured Gmsh rows are those with Mesh.CrossFieldClosestPoint=0.
#   3. paraquad meshes the same rings split at their midpoints (bench/poly_midpoints.py) at
#      size H/2 (`--method none --threads 1`): the same boundary vertices as Gmsh's mesh.
#   Both meshes are measured by `paraquad quality MESH --region SPLIT.poly` (so the same
#   boundary is checked for both), and by tests/tools/check.py with the same region.
# NAME is how the row is named (its boundary segments, or its final size for the Gulf).
# A row NAME=INPUT@H of ALONE is paraquad only: `paraquad mesh INPUT --method none --size H
# --threads 1`, its report's figures, check.py on its mesh. A row NAME=INPUT@H@K of PIPELINE
# is the whole pipeline, `paraquad mesh INPUT -k K --size H` on every core (cvt-gp).
#
#   PAIRS, ALONE, PIPELINE   the cases (defaults below, by mode; "" for none)
#   GMSH_SETTINGS     Gmsh settings run one after the other on every pair, separated by '|',
#                     each a `gmsh -string` command list, the empty one Gmsh's defaults; every
#                     row names its non-default settings. Default
#                     "|Mesh.CrossFieldClosestPoint=0;" (the defaults, then the setting
#                     bench/mesh_vs_gmsh.sh has always used; Gmsh 4.8's default is 1)
#   GMSH_FALLBACK     added to a setting whose run did not finish in GMSH_TIMEOUT, and run
#                     again (FULL default "Mesh.RecombineOptimizeTopology=0;", which finished
#                     key:20000 where Gmsh's topology optimisation had not in 9 000 s); quick ""
#   GMSH_TIMEOUT      seconds per Gmsh run (quick 1800, FULL 5400)
#   GMSH=0            paraquad's side of the pairs only
#   CHECK=0           skip tests/tools/check.py (it takes about 6 s per 10^6 quads)
#   OUT=FILE          write the Markdown there instead of stdout
#   KEEP=DIR          keep meshes, reports and logs (default: a temporary directory)
#   BIN               the paraquad binary (default build/release/paraquad)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/release/paraquad}
FULL=${FULL:-0}
if [[ $FULL == 1 ]]; then
  PAIRS=${PAIRS-"key:4000=builtin:key:2000 pipe:4000=builtin:pipe:2000 key:12000=builtin:key:6000 key:20000=builtin:key:10000 pipe:20000=builtin:pipe:10000 gulf@2000=data/gulf_of_mexico.poly.gz@4000 gulf@400=data/gulf_of_mexico.poly.gz@800"}
  ALONE=${ALONE-"gulf@2000=data/gulf_of_mexico.poly.gz@2000 gulf@400=data/gulf_of_mexico.poly.gz@400 key:26000=builtin:key:26000"}
  PIPELINE=${PIPELINE-"gulf@400=data/gulf_of_mexico.poly.gz@400@64 key:20000=builtin:key:20000@0@64"}
  GMSH_FALLBACK=${GMSH_FALLBACK-"Mesh.RecombineOptimizeTopology=0;"}
  GMSH_TIMEOUT=${GMSH_TIMEOUT:-5400}
  mode="FULL=1"
else
  PAIRS=${PAIRS-"key:4000=builtin:key:2000 pipe:4000=builtin:pipe:2000"}
  ALONE=${ALONE-"gulf@2000=data/gulf_of_mexico.poly.gz@2000 gulf@400=data/gulf_of_mexico.poly.gz@400"}
  PIPELINE=${PIPELINE-"gulf@400=data/gulf_of_mexico.poly.gz@400@64"}
  GMSH_FALLBACK=${GMSH_FALLBACK-}
  GMSH_TIMEOUT=${GMSH_TIMEOUT:-1800}
  mode="quick"
fi
GMSH_SETTINGS=${GMSH_SETTINGS-"|Mesh.CrossFieldClosestPoint=0;"}
CHECK=${CHECK:-1}
PY=/usr/bin/python3
source bench/bench_lib.sh
bench_workdir
[[ -x $BIN ]] || { echo "headline.sh: no $BIN (build the release preset first)" >&2; exit 2; }
results=$work/results.jsonl
: > "$results"
log() { echo "headline.sh: $*" >&2; }

parse_case() {  # NAME=INPUT[@H[@K]] -> name, input, size (array: --size H or empty), k
  name=${1%%=*}
  local spec=${1#*=} rest
  input=${spec%%@*}
  rest=${spec#"$input"}
  rest=${rest#@}
  size=()
  k=${rest#*@}
  [[ $rest == *@* ]] || k=""
  rest=${rest%%@*}
  [[ -n $rest && $rest != 0 ]] && size=(--size "$rest")
  return 0
}

single() {  # kind (alone|pipeline) NAME=INPUT[@H[@K]]: paraquad by itself, one row
  local kind=$1 base args what
  parse_case "$2"
  if [[ $kind == alone ]]; then
    args=(--method none "${size[@]}" --threads 1)
  else
    args=(-k "$k" "${size[@]}")
  fi
  what="paraquad mesh $input ${args[*]}"
  [[ $kind == pipeline ]] && what="$what (cvt-gp, $(nproc) threads)"
  base="$work/${name//[:\/@]/_}.$kind"
  log "$name: $what"
  timed "$base" "$BIN" mesh "$input" "${args[@]}" -o "$base.msh" --report "$base.json"
  measure "$base.msh" "$name" "$what" "$kind" "$WALL" "$CPU" "$RSS" 0
}

measure() {  # mesh case mesher kind wall cpu rss_kb status [region]: quality + check.py -> a JSON line
  local msh=$1 case=$2 label=$3 kind=$4 wall=$5 cpu=$6 rss=$7 status=$8 region=${9:-}
  local q=$msh.quality.json c=$msh.check.json reg=()
  [[ -n $region ]] && reg=(--region "$region")
  rm -f "$q" "$c"
  if [[ $kind == alone || $kind == pipeline ]]; then
    cp "${msh%.msh}.json" "$q"  # the mesher's own report (it checked the prepared boundary)
  else
    "$BIN" quality "$msh" "${reg[@]}" --report "$q" > /dev/null 2> "$msh.quality.err" || true
  fi
  if [[ $CHECK == 1 ]]; then
    "$PY" tests/tools/check.py mesh "$msh" "${reg[@]}" > "$c" 2> "$msh.check.err" || true
  fi
  "$PY" - "$case" "$label" "$kind" "$wall" "$cpu" "$rss" "$status" "$q" "$c" "$msh" >> "$results" <<'PY'
import json, os, sys
case, label, kind, wall, cpu, rss, status, q, c, msh = sys.argv[1:11]
rec = {"case": case, "mesher": label, "kind": kind, "wall": float(wall), "cpu": float(cpu),
       "rss_kb": int(rss), "status": status}
if os.path.getsize(q) if os.path.exists(q) else 0:
    rep = json.load(open(q))
    rec["mesh"] = rep["mesh"]
    rec["problems"] = rep.get("problems", rep["mesh"].get("problems"))
else:
    rec["mesh"] = None
    err = open(msh + ".quality.err").read() if os.path.exists(msh + ".quality.err") else ""
    rec["quality_error"] = err.strip()[-200:]
if os.path.exists(c) and os.path.getsize(c):
    try:
        rec["check"] = json.load(open(c))
    except ValueError:
        rec["check"] = {"error": open(c).read()[-200:]}
print(json.dumps(rec))
PY
}

stopped() {  # case mesher wall rss why
  "$PY" -c 'import json,sys; print(json.dumps({"case": sys.argv[1], "mesher": sys.argv[2], "kind": "gmsh", "wall": float(sys.argv[3]), "rss_kb": int(sys.argv[4]), "stopped": sys.argv[5]}))' \
    "$1" "$2" "$3" "$4" "$5" >> "$results"
}

run_gmsh() {  # case base label [string]: one Gmsh run on $base.geo; returns 124 on a timeout
  local case=$1 base=$2 label=$3 str=${4:-} tag status=0 opts=()
  tag=$base.gm$(echo -n "$str" | md5sum | cut -c1-6)
  [[ -n $str ]] && opts=(-string "$str")
  log "$case: $label"
  rm -f "$tag.msh"
  timed "$tag" timeout "$GMSH_TIMEOUT" gmsh -nt 1 "${opts[@]}" "$base.geo" -2 -o "$tag.msh" || status=$?
  if [[ $status != 0 ]]; then
    # Gmsh 4.8 can crash on exit after writing its mesh (the Gulf of Mexico: signal 11).
    if [[ $status != 124 && -s $tag.msh ]] && grep -aq "Stopped on" "$tag.out"; then
      label="$label (crashed on exit after writing, status $status)"
    else
      local why="timeout ${GMSH_TIMEOUT} s"
      if ((status > 128 && status != 124)); then
        why="crashed (signal $((status - 128))) before writing a mesh"
      elif [[ $status != 124 ]]; then
        why="exit status $status: $(tail -c 100 "$tag.err" | tr '\n|' '  ')"
      fi
      stopped "$case" "$label" "$WALL" "$RSS" "$why; last: $(grep -a 'Info' "$tag.out" | tail -n 1 | tr -d '|')"
      return "$status"
    fi
  fi
  measure "$tag.msh" "$case" "$label" gmsh "$WALL" "$CPU" "$RSS" "$status" "$base.half.poly"
}

gmsh_label() {  # settings -> the row's name of the Gmsh run
  local l="Gmsh 4.8 alg. 8 + blossom full-quad, size h, -nt 1"
  if [[ -z $1 ]]; then echo "$l, Gmsh's defaults otherwise"; else echo "$l, NON-DEFAULT: $1"; fi
}

start_load=$(cut -d' ' -f1-3 /proc/loadavg)
start_date=$(date -u '+%Y-%m-%d %H:%M UTC')
for pair in $PAIRS; do
  parse_case "$pair"
  base="$work/${name//[:\/@]/_}"
  log "$name: preparing the boundary of $input ${size[*]}"
  "$BIN" mesh "$input" --method none "${size[@]}" --threads 1 -o "$base.prep.msh" \
    --report "$base.prep.json" > /dev/null
  h=$("$PY" -c "import json,sys; print(json.load(open(sys.argv[1]))['params']['size'])" "$base.prep.json")
  half=$("$PY" -c "import sys; print(repr(float(sys.argv[1]) / 2))" "$h")
  "$PY" bench/mesh_boundary_poly.py "$base.prep.msh" "$base.prep.poly"
  "$PY" bench/poly_midpoints.py "$base.prep.poly" "$base.half.poly"
  "$PY" bench/gmsh_geo.py "$base.prep.poly" "$base.geo" "$h" 8 --whole --gmsh-defaults
  segs=$(head -n 1 "$base.half.poly" | cut -d' ' -f1)
  "$PY" -c 'import json,sys; print(json.dumps({"case": sys.argv[1], "kind": "pair", "input": sys.argv[2], "h": float(sys.argv[3]), "segments": int(sys.argv[4])}))' \
    "$name" "$input" "$h" "$segs" >> "$results"
  # paraquad, Gmsh, paraquad again: both sides see the same load.
  log "$name: paraquad at h/2"
  timed "$base.pq" "$BIN" mesh "$base.half.poly" --method none --size "$half" --threads 1 \
    -o "$base.pq.msh" --report "$base.pq.json"
  measure "$base.pq.msh" "$name" "paraquad, --size h/2 --threads 1" paraquad "$WALL" "$CPU" "$RSS" 0 "$base.half.poly"
  settings=()
  [[ ${GMSH:-1} == 1 ]] && IFS='|' read -r -a settings <<< "$GMSH_SETTINGS|"
  for s in "${settings[@]}"; do  # "" is Gmsh's defaults
    s=${s// /}
    status=0
    run_gmsh "$name" "$base" "$(gmsh_label "$s")" "$s" || status=$?
    if [[ $status == 124 && -n $GMSH_FALLBACK ]]; then
      run_gmsh "$name" "$base" "$(gmsh_label "$s$GMSH_FALLBACK")" "$s$GMSH_FALLBACK" || true
    fi
  done
  log "$name: paraquad again"
  timed "$base.pq2" "$BIN" mesh "$base.half.poly" --method none --size "$half" --threads 1 \
    -o "$base.pq2.msh" --report "$base.pq2.json"
  same=different
  cmp -s "$base.pq.msh" "$base.pq2.msh" && same=same
  "$PY" -c 'import json,sys; print(json.dumps({"case": sys.argv[1], "kind": "again", "wall": float(sys.argv[2]), "same": sys.argv[3]}))' \
    "$name" "$WALL" "$same" >> "$results"
done
for one in $ALONE; do single alone "$one"; done
for one in $PIPELINE; do single pipeline "$one"; done
end_load=$(cut -d' ' -f1-3 /proc/loadavg)

cmd="bash bench/headline.sh"
[[ $mode == FULL=1 ]] && cmd="FULL=1 $cmd"
"$PY" bench/headline_table.py "$results" \
  --command "$cmd" \
  --commit "$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src app CMakeLists.txt 'bench/*.sh' 'bench/*.py' || echo ' (+ uncommitted changes)')" \
  --machine "nproc $(nproc), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(free -g | awk '/Mem:/ {print $2}') GiB RAM" \
  --gmsh "$(gmsh --version 2>&1 | tail -n 1)" \
  --when "$start_date" --load "$start_load" --load-end "$end_load" \
  --mode "$mode" --timeout "$GMSH_TIMEOUT" > "${OUT:-/dev/stdout}"
