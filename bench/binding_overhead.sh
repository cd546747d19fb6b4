#!/usr/bin/env bash
# The library's overhead against the command line (issue 23): the same job, builtin:key:20000
# (about 5.7 million quads) at -k 16, run RUNS times each way, alternately:
#   cli      `paraquad mesh builtin:key:20000 -k 16 [-o F]`, wall time of the process
#   python   `paraquad.mesh("builtin:key:20000", k=16[, output=F])` in one Python process,
#            the call alone (the import excluded), and then m.points/m.quads touched
#   python+hp the same with GLIBC_TUNABLES=glibc.malloc.hugetlb=1 set before Python starts,
#            as the command line sets it for itself (app/huge_pages.cpp: it starts itself
#            again with it; a library cannot, malloc reads it once at process start)
# with and without writing the .msh. Prints a table of medians and the ratios.
# Usage: bench/binding_overhead.sh [BUILD_DIR] [RUNS]   (defaults build/release, 3)
set -euo pipefail
build=${1:-build/release} runs=${2:-3}
bin=$build/paraquad py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
region=builtin:key:20000
cli_time() {  # args: extra options; prints seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$bin" mesh "$region" -k 16 "$@" >/dev/null
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
py_time() {  # args: output path or "", tunables; prints seconds of the call, of touching the arrays
  GLIBC_TUNABLES=$2 PYTHONPATH=$build/python "$py" - "$region" "$1" <<'PY'
import sys, time
import numpy as np
import paraquad
region, output = sys.argv[1], sys.argv[2]
t0 = time.perf_counter()
m = paraquad.mesh(region, k=16, output=output or None)
t1 = time.perf_counter()
s = float(m.points[:, 0].sum()) + float(m.quads[:, 0].sum())
t2 = time.perf_counter()
print(f"{t1 - t0:.4f} {t2 - t1:.4f} {len(m.quads)}")
PY
}
declare -a cli_plain cli_write py_plain py_write hp_plain hp_write
hp=glibc.malloc.hugetlb=1
for i in $(seq 1 "$runs"); do
  cli_plain+=("$(cli_time)")
  read -r t touch quads < <(py_time "" "")
  py_plain+=("$t")
  read -r t touch quads < <(py_time "" "$hp")
  hp_plain+=("$t")
  cli_write+=("$(cli_time -o "$work/cli.msh")")
  read -r t touch quads < <(py_time "$work/py.msh" "")
  py_write+=("$t")
  cmp -s "$work/cli.msh" "$work/py.msh" || { echo "the .msh files differ"; exit 1; }
  read -r t touch quads < <(py_time "$work/py.msh" "$hp")
  hp_write+=("$t")
  cmp -s "$work/cli.msh" "$work/py.msh" || { echo "the .msh files differ"; exit 1; }
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
cp=$(median "${cli_plain[@]}") pp=$(median "${py_plain[@]}")
cw=$(median "${cli_write[@]}") pw=$(median "${py_write[@]}")
hpp=$(median "${hp_plain[@]}") hpw=$(median "${hp_write[@]}")
echo "builtin:key:20000 -k 16: $quads quads; medians of $runs runs (s); the .msh files identical"
printf '%-20s %8s %8s %8s %10s %8s\n' "job" "cli" "python" "py/cli" "python+hp" "/cli"
printf '%-20s %8.3f %8.3f %8.3f %10.3f %8.3f\n' "mesh" "$cp" "$pp" "$(echo "$pp / $cp" | bc -l)" \
  "$hpp" "$(echo "$hpp / $cp" | bc -l)"
printf '%-20s %8.3f %8.3f %8.3f %10.3f %8.3f\n' "mesh + write .msh" "$cw" "$pw" \
  "$(echo "$pw / $cw" | bc -l)" "$hpw" "$(echo "$hpw / $cw" | bc -l)"
echo "touching m.points and m.quads after the call: ${touch} s (views, no copy)"
echo "all runs (s): cli ${cli_plain[*]} | python ${py_plain[*]} | python+hp ${hp_plain[*]}"
echo "  with -o: cli ${cli_write[*]} | python ${py_write[*]} | python+hp ${hp_write[*]}"
