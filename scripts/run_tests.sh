#!/usr/bin/env bash
# run_tests.sh CONFIG TESTDIR RUNNER [FLIGHT_OBJECTS...]
#
# Runs every CMocka test binary in TESTDIR (through RUNNER, e.g. qemu-aarch64,
# when cross-built), one line per suite on stdout, then checks the flight
# objects' symbol tables for heap calls, and ends with the plain line
# "CONFIG: N passed, N failed".  Suites run with TAP output so a crashed suite
# still counts every test it did not finish as failed.  Full logs go to
# TESTDIR/../logs/.  Exit status is non-zero on any failure.
set -uo pipefail
cfg=$1; dir=$2; runner=$3; shift 3
objs=("$@")
logs="$dir/../logs"; mkdir -p "$logs"
nm=${NM:-nm}
total_pass=0; total_fail=0; total_skip=0

for t in "$dir"/test_*; do
  [[ -x "$t" && ! "$t" == *.d && ! "$t" == *.o ]] || continue
  name=$(basename "$t")
  log="$logs/$name.log"
  start=$(date +%s.%N)
  # Each suite gets its own scratch folder for the files it writes.
  scratch=$(mktemp -d "${TMPDIR:-/tmp}/lrv-$name.XXXXXX")
  LRV_TEST_TMP="$scratch" CMOCKA_MESSAGE_OUTPUT=TAP timeout 900 $runner "$t" >"$log" 2>&1
  rc=$?
  rm -rf "$scratch"
  secs=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN{printf "%.1f", e-s}')
  plan=$(grep -m1 -oE '^1\.\.[0-9]+' "$log" | cut -d. -f3)
  pass=$(grep -cE '^ok [0-9]+' "$log")
  skip=$(grep -cE '^not ok [0-9]+ # SKIP' "$log")
  fail=$(( $(grep -cE '^not ok [0-9]+' "$log") - skip ))
  [[ -n "$plan" ]] || plan=$((pass + fail + skip))
  missing=$((plan - pass - fail - skip))
  (( missing > 0 )) && fail=$((fail + missing))
  (( rc != 0 && fail == 0 )) && fail=1
  note=""
  (( rc > 128 )) && note=" (crashed: signal $((rc - 128)))"
  (( rc == 124 )) && note=" (timed out)"
  (( skip > 0 )) && note="$note ($skip skipped: $(grep -m1 -E '^# ' "$log" | sed 's/^# //'))"
  printf '[%s] %-28s %4d passed, %d failed  %6ss%s\n' "$cfg" "$name" "$pass" "$fail" "$secs" "$note"
  if (( fail > 0 )); then
    grep -E '^not ok|^# |error|Error|FAIL|runtime error|Sanitizer' "$log" | head -20 | sed 's/^/    /'
    echo "    full log: $log"
  fi
  total_pass=$((total_pass + pass)); total_fail=$((total_fail + fail)); total_skip=$((total_skip + skip))
done

# Flight objects must not reference the allocator at all (SPEC section 5):
# one check per object.
heap_refs() {
  "$nm" -u "$1" 2>/dev/null | awk '{print $NF}' |
    grep -E '^(malloc|calloc|realloc|free|reallocarray|aligned_alloc|posix_memalign|memalign|valloc|pvalloc|strdup|strndup)(@.*)?$' || true
}
sym_pass=0; sym_fail=0
# The scan must flag the probe object, which calls malloc on purpose.
if [[ -n "${PROBE_OBJ:-}" ]]; then
  if [[ -n "$(heap_refs "$PROBE_OBJ")" ]]; then sym_pass=$((sym_pass + 1))
  else sym_fail=$((sym_fail + 1)); echo "    heap-symbol scan did not flag $PROBE_OBJ: the scan is broken"; fi
fi
for o in "${objs[@]}"; do
  bad=$(heap_refs "$o")
  if [[ -n "$bad" ]]; then
    sym_fail=$((sym_fail + 1)); echo "    heap symbol in flight object $o: $bad"
  else
    sym_pass=$((sym_pass + 1))
  fi
done
if (( sym_pass + sym_fail > 0 )); then
  printf '[%s] %-28s %4d passed, %d failed\n' "$cfg" "heap-symbols" "$sym_pass" "$sym_fail"
fi
total_pass=$((total_pass + sym_pass)); total_fail=$((total_fail + sym_fail))

# Flight code compiles with kernels/, src/ and weights/ on its include path
# only: a flight file that includes a platform/ header must not compile,
# while the same file compiles with host code's path (Makefile INCS_FLIGHT).
if [[ -n "${INCLUDE_PROBE_FLIGHT:-}" && -n "${INCLUDE_PROBE_HOST:-}" ]]; then
  inc_pass=0; inc_fail=0
  if $INCLUDE_PROBE_FLIGHT >/dev/null 2>&1; then
    inc_fail=$((inc_fail + 1)); echo "    flight include path: a flight file could include platform/log/lrv_log.h"
  else inc_pass=$((inc_pass + 1)); fi
  if $INCLUDE_PROBE_HOST >/dev/null 2>&1; then inc_pass=$((inc_pass + 1))
  else inc_fail=$((inc_fail + 1)); echo "    flight include path: the probe does not compile even with the host path"; fi
  printf '[%s] %-28s %4d passed, %d failed\n' "$cfg" "flight-include-path" "$inc_pass" "$inc_fail"
  total_pass=$((total_pass + inc_pass)); total_fail=$((total_fail + inc_fail))
fi

# The DrLIM experiments' quick checks (scripts/drlim/quickcheck.py, TAP;
# host build only): counted like a suite.
if [[ -n "${DRLIM_CHECK:-}" ]]; then
  log="$logs/drlim-quickcheck.log"; start=$(date +%s.%N)
  OMP_NUM_THREADS=1 timeout 900 $DRLIM_CHECK >"$log" 2>&1; rc=$?
  secs=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN{printf "%.1f", e-s}')
  plan=$(grep -m1 -oE '^1\.\.[0-9]+' "$log" | cut -d. -f3)
  pass=$(grep -cE '^ok [0-9]+' "$log"); skip=$(grep -cE '^not ok [0-9]+ # SKIP' "$log")
  fail=$(( $(grep -cE '^not ok [0-9]+' "$log") - skip ))
  [[ -n "$plan" ]] || plan=$((pass + fail + skip))
  (( plan - pass - fail - skip > 0 )) && fail=$((plan - pass - skip))
  (( rc != 0 && fail == 0 )) && fail=1
  note=""; (( skip > 0 )) && note=" ($skip skipped: $(grep -m1 -E '# SKIP' "$log" | sed 's/.*# SKIP //'))"
  printf '[%s] %-28s %4d passed, %d failed  %6ss%s\n' "$cfg" "drlim-quickcheck" "$pass" "$fail" "$secs" "$note"
  if (( fail > 0 )); then
    grep -E '^not ok|^# ' "$log" | head -20 | sed 's/^/    /'; echo "    full log: $log"
  fi
  total_pass=$((total_pass + pass)); total_fail=$((total_fail + fail)); total_skip=$((total_skip + skip))
fi

mkdir -p build
echo "$cfg $total_pass $total_fail" > "build/test-summary-$cfg.txt"
(( total_skip > 0 )) && echo "$cfg: $total_skip skipped (see the suites above)"
echo "$cfg: $total_pass passed, $total_fail failed"
(( total_fail == 0 ))
