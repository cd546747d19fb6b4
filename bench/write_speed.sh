#!/usr/bin/env bash
# Writing time of every mesh file format on one mesh (issue 22): the same region and options
# meshed once per format, the report's timing_s.write and the file's size, against .msh.
#   bash bench/write_speed.sh [REGION] [MESH OPTIONS...]
# Defaults: the Gulf of Mexico at 475 m, k = 64 (about 10^7 quads). BIN= the binary,
# OUT= the folder for the files (deleted after each run; default a temporary one).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/release/paraquad}
REGION=${1:-data/gulf_of_mexico.poly.gz}
shift || true
OPTIONS=("$@")
[ ${#OPTIONS[@]} -eq 0 ] && OPTIONS=(--size 475 -k 64)
OUT=${OUT:-$(mktemp -d)}
mkdir -p "$OUT"
echo "# $REGION ${OPTIONS[*]} ($(git rev-parse --short HEAD), $(date -u +%F))"
echo "| format | write s | bytes | against .msh | quads | mesh s |"
echo "|---|---|---|---|---|---|"
msh_s=""
for spec in "msh:" "msh:--binary" "vtu:" "gr3:" "14:" "2dm:" "nc:"; do
  ext=${spec%%:*}
  extra=${spec#*:}
  file="$OUT/m.$ext"
  # shellcheck disable=SC2086
  "$BIN" mesh "$REGION" "${OPTIONS[@]}" $extra -o "$file" --report "$OUT/r.json" > /dev/null 2>&1
  read -r write quads mesh < <(python3 -c "
import json; r = json.load(open('$OUT/r.json'))
t = r['timing_s']; print('%.3f' % t['write'], r['mesh']['n_quads'], '%.1f' % t['mesh'])")
  bytes=$(stat -c %s "$file")
  [ -z "$msh_s" ] && msh_s=$write
  ratio=$(python3 -c "print(f'x{$write / $msh_s:.2f}')")
  name=".$ext${extra:+ $extra}"
  echo "| \`$name\` | $write | $bytes | $ratio | $quads | $mesh |"
  rm -f "$file" "$OUT"/.m.* 2>/dev/null || true
done
