# Shared by bench/mesh_vs_gmsh.sh and bench/headline.sh (sourced, not run).

# bench_workdir: sets $work to $KEEP (kept) or to a temporary directory removed at exit.
bench_workdir() {
  if [[ -n ${KEEP:-} ]]; then
    work=$KEEP
    mkdir -p "$work"
  else
    work=$(mktemp -d)
    trap 'rm -rf "$work"' EXIT
  fi
}

# timed OUT_PREFIX COMMAND...: runs COMMAND under /usr/bin/time (stdout to OUT_PREFIX.out,
# stderr to OUT_PREFIX.err) and sets WALL (s), CPU (user + sys, s) and RSS (peak, kB);
# returns the command's status.
timed() {
  local status=0 user sys
  /usr/bin/time -f "%e %U %S %M" -o "$1.time" "${@:2}" > "$1.out" 2> "$1.err" || status=$?
  # On failure GNU time writes "Command exited with non-zero status N" first: the figures
  # are on the last line.
  read -r WALL user sys RSS < <(tail -n 1 "$1.time")
  CPU=$(echo "$user + $sys" | bc)
  return "$status"
}
