#!/usr/bin/env bash
# The quad mesher against Gmsh 4.8 on the same prepared boundary and size (issue 3):
# paraquad mesh --method none, and Gmsh's frontal-Delaunay for quads + blossom full-quad
# recombination (Mesh.Algorithm 8, RecombineAll 1, RecombinationAlgorithm 3,
# CrossFieldClosestPoint 0), one thread each, in the same run. Quality of both meshes is
# measured by `paraquad quality` (the SPEC §2 figures).
#   CASES="builtin:key:4000 builtin:pipe:4000"   inputs, each INPUT or INPUT@H (size H);
#                                                 Gmsh is skipped for GMSH=0
# Gmsh meshes paraquad's prepared boundary (the boundary of paraquad's mesh, which is the
# input's where it was kept as given and the resampled rings where not) at the same size.
#   GMSH_ALGS="8 6"   Gmsh algorithms: 8 frontal-Delaunay for quads, 6 Delaunay (+ blossom)
#   GMSH_TIMEOUT=1800 seconds before a Gmsh run is stopped (its row then says so)
#   GMSH_STRING="..." extra Gmsh commands parsed at its startup (gmsh -string), e.g.
#                     "Mesh.RecombineOptimizeTopology=0;" (their row's label says so)
#   GRADED="HMIN HMAX GRADE"  a graded mesh instead (paraquad --size-min HMIN --size-max HMAX
#                     --grade GRADE; Gmsh the same distance rule as a Distance + Threshold
#                     background field, gmsh_geo.py --threshold); INPUT@H is then ignored
#   KEEP=DIR          keep the meshes, reports and logs in DIR (default: a temporary
#                     directory, removed at the end)
# Prints one Markdown table row per mesher and input.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/release/paraquad}
CASES=${CASES:-"builtin:key:4000 builtin:pipe:4000"}
GMSH=${GMSH:-1}
GMSH_ALGS=${GMSH_ALGS:-8}
GMSH_TIMEOUT=${GMSH_TIMEOUT:-1800}
source bench/bench_lib.sh
bench_workdir

row() {  # name mesher wall rss report.json
  /usr/bin/python3 - "$@" <<'PY'
import json, sys
name, mesher, wall, rss_kb, rep = sys.argv[1:6]
m = json.load(open(rep))["mesh"]
q = m["n_quads"]
print(f"| {name} | {mesher} | {q} | {m['n_non_quads']} | {float(wall):.2f} | {q / float(wall):,.0f} | "
      f"{int(rss_kb) * 1024 / max(q, 1):.0f} | {m['sj_mean']:.4f} | {m['sj_std']:.4f} | {m['sj_min']:.3f} | "
      f"{m['singularities']} | {m['singularities_boundary']} | {m['valid']} |")
PY
}

echo "| input | mesher | quads | non-quads | wall s | quads/s | peak B/quad | SJ mean | SJ std | SJ min | singular | singular (bdry) | valid |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
for case in $CASES; do
  input=${case%@*}
  size=()
  [[ $case == *@* ]] && size=(--size "${case##*@}")
  geo_flags=()
  if [[ -n ${GRADED:-} ]]; then
    read -r g_min g_max g_grade <<< "$GRADED"
    size=(--size-min "$g_min" --size-max "$g_max" --grade "$g_grade")
    geo_flags=(--threshold "$g_min" "$g_max" "$g_grade")
  fi
  name=${case#builtin:}
  name=${name##*/}
  base="$work/${name//[:\/@]/_}"
  $BIN info "$input" -o "$base.poly" > /dev/null
  timed "$base.pq" $BIN mesh "$base.poly" --method none "${size[@]}" -o "$base.pq.msh" --report "$base.pq.json"
  row "$name" "paraquad" "$WALL" "$RSS" "$base.pq.json"
  h=$(/usr/bin/python3 -c "import json; print(json.load(open('$base.pq.json'))['params']['size'])")
  /usr/bin/python3 bench/mesh_boundary_poly.py "$base.pq.msh" "$base.prepared.poly"
  if [[ $GMSH == 1 ]]; then
    for alg in $GMSH_ALGS; do
      label="Gmsh 4.8 alg. $alg + blossom"
      [[ -n ${GRADED:-} ]] && label="$label, Threshold field"
      gmsh_string=()
      if [[ -n ${GMSH_STRING:-} ]]; then
        gmsh_string=(-string "$GMSH_STRING")
        label="$label, $GMSH_STRING"
      fi
      /usr/bin/python3 bench/gmsh_geo.py "$base.prepared.poly" "$base.$alg.geo" "$h" "$alg" "${geo_flags[@]}"
      status=0
      timed "$base.gm$alg" timeout "$GMSH_TIMEOUT" gmsh "${gmsh_string[@]}" "$base.$alg.geo" -2 -o "$base.gm$alg.msh" || status=$?
      if [[ $status != 0 ]]; then
        # Gmsh 4.8 can crash on exit after writing its mesh (the Gulf of Mexico at 2 km and
        # 400 m: signal 11): the file written is measured, and the label says so.
        if [[ $status != 124 && -s $base.gm$alg.msh ]] && grep -aq "Stopped on" "$base.gm$alg.out"; then
          label="$label (crashed on exit after writing, status $status)"
        else
          echo "| $name | $label | stopped after ${WALL} s at ${RSS} kB (timeout ${GMSH_TIMEOUT} s, or failed: $(tail -c 100 "$base.gm$alg.err" | tr '\n' ' ')); last: $(grep -a 'Info' "$base.gm$alg.out" | tail -n 1 | tr -d '|') |"
          continue
        fi
      fi
      if ! $BIN quality "$base.gm$alg.msh" --report "$base.gm$alg.json" 2> "$base.gm$alg.qerr" ||
        [[ ! -s $base.gm$alg.json ]]; then
        # An invalid mesh still gets a report; no report means quality could not read it.
        [[ -s $base.gm$alg.json ]] || {
          echo "| $name | $label | meshed in ${WALL} s; quality gave no report: $(tail -c 160 "$base.gm$alg.qerr" | tr '\n' ' ') |"
          continue
        }
      fi
      row "$name" "$label" "$WALL" "$RSS" "$base.gm$alg.json"
    done
  fi
done
