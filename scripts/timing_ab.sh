#!/usr/bin/env bash
# timing_ab.sh A_TIMING B_TIMING [-r ROUNDS] ENTRY...
#
# Two builds of lrv-timing side by side in one run: for each ENTRY, ROUNDS
# rounds that each run A then B (`--run ENTRY`, itself a median of the
# entry's timed steps), so both see the same machine load; prints each
# side's median over the rounds and the ratio B / A, then callgrind's
# instruction count of one step of each (`--once ENTRY`, repeatable whatever
# the load).  Typical use: A = lrv-timing of the previous commit (a git
# worktree built with `make T=host build/bin/lrv-timing`), B = this tree's.
# Never fails on speed; exits 1 when an entry fails to run.
set -uo pipefail
usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; }
[[ $# -ge 3 ]] || { usage; exit 2; }
A=$1; B=$2; shift 2
rounds=5
if [[ "$1" == "-r" ]]; then rounds=$2; shift 2; fi
[[ -x "$A" && -x "$B" ]] || { echo "timing_ab: $A or $B is not an executable" >&2; exit 2; }
median() { sort -g | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }
run_ms() { "$1" --run "$2" 2>/dev/null | grep -oE 'median [0-9.]+ ms' | head -1 | awk '{print $2}'; }
ir() {
  local out; out=$(mktemp)
  valgrind --tool=callgrind --callgrind-out-file="$out" --toggle-collect=lrv_timing_step_once \
    "$1" --once "$2" >/dev/null 2>&1
  awk '/^(summary|totals):/ {print $2; exit}' "$out"; rm -f "$out"
}
rc=0
printf '| entry | A median ms | B median ms | B / A | A Ir | B Ir | B / A Ir |\n|---|---|---|---|---|---|---|\n'
for e in "$@"; do
  ta=(); tb=()
  for ((i = 0; i < rounds; i++)); do
    echo "timing_ab: $e round $((i + 1))/$rounds" >&2
    a=$(run_ms "$A" "$e"); b=$(run_ms "$B" "$e")
    [[ -n "$a" && -n "$b" ]] || { echo "timing_ab: $e did not run on one side" >&2; rc=1; continue 2; }
    ta+=("$a"); tb+=("$b")
  done
  ma=$(printf '%s\n' "${ta[@]}" | median); mb=$(printf '%s\n' "${tb[@]}" | median)
  ia=$(ir "$A" "$e"); ib=$(ir "$B" "$e")
  awk -v e="$e" -v ma="$ma" -v mb="$mb" -v ia="$ia" -v ib="$ib" 'BEGIN {
    printf "| %s | %.3f | %.3f | %.3f | %s | %s | %s |\n", e, ma, mb, mb / ma, ia, ib,
      (ia > 0 && ib > 0) ? sprintf("%.4f", ib / ia) : "-" }'
done
exit $rc
