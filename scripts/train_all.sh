#!/usr/bin/env bash
# train_all.sh - scripts/train_conv.py once per method, two at a time (one
# torch thread each: the machine's two cores), on the same datasets.
#
# usage: scripts/train_all.sh METHOD... -- DATASET_DIR... [-- TRAIN_CONV_OPTION...]
#   env TRAIN_JOBS (default 2), WORK (default build/train_work)
# Each method's output goes to WORK/<method>.log; its lines are also printed,
# prefixed with its name, as they come.  Exits non-zero if any method failed,
# naming it, after the others have finished.  Prints each one's wall time.
set -euo pipefail
methods=()
while [ $# -gt 0 ] && [ "$1" != -- ]; do methods+=("$1"); shift; done
[ $# -gt 0 ] || { echo "train_all: usage: train_all.sh METHOD... -- DATASET_DIR... [-- OPTION...]" >&2; exit 2; }
shift
datasets=()
while [ $# -gt 0 ] && [ "$1" != -- ]; do datasets+=("$1"); shift; done
[ $# -gt 0 ] && shift
opts=("$@")
[ ${#methods[@]} -gt 0 ] && [ ${#datasets[@]} -gt 0 ] || { echo "train_all: no methods or no datasets" >&2; exit 2; }
JOBS=${TRAIN_JOBS:-2}
WORK=${WORK:-build/train_work}
mkdir -p "$WORK"
t0=$SECONDS
declare -A pid_of=() start_of=()
failed=()
run_one() {
    local m=$1
    /usr/bin/python3 scripts/train_conv.py --method "$m" "${datasets[@]}" "${opts[@]}" 2>&1 \
        | tee "$WORK/$m.log" | sed -u "s/^/[$m] /"
    return "${PIPESTATUS[0]}"
}
wait_one() {
    local done_pid k rc=0
    wait -n -p done_pid || rc=$?
    for k in "${!pid_of[@]}"; do
        if [ "${pid_of[$k]}" = "$done_pid" ]; then
            echo "train_all: $k finished in $((SECONDS - start_of[$k])) s (exit $rc)" >&2
            [ "$rc" = 0 ] || failed+=("$k")
            unset "pid_of[$k]"
        fi
    done
}
for m in "${methods[@]}"; do
    while [ ${#pid_of[@]} -ge "$JOBS" ]; do wait_one; done
    start_of[$m]=$SECONDS
    run_one "$m" &
    pid_of[$m]=$!
done
while [ ${#pid_of[@]} -gt 0 ]; do wait_one; done
echo "train_all: ${#methods[@]} methods in $((SECONDS - t0)) s wall, $JOBS at a time" >&2
if [ ${#failed[@]} -gt 0 ]; then
    echo "train_all: failed: ${failed[*]} (logs in $WORK/)" >&2
    exit 1
fi
