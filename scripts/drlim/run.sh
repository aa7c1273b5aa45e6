#!/usr/bin/env bash
# run.sh [OUT] - the three DrLIM experiments of the seed's chapters 2 and 3
# (make drlim): digits, faces and the rendered object, two at a time (one
# torch thread each: digits in one job, faces then the object in the
# other), then the Markdown table OUT/drlim.md.  Deterministic from SEED
# (default 1).  Each job's whole output is OUT/<job>.log; progress lines are
# printed as they come.  Data: LRV_DATA (default ../shared/data beside the
# repository).
set -euo pipefail
case "${1:-}" in -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; esac
out=${1:-build/drlim}
seed=${SEED:-1}
here=$(cd "$(dirname "$0")" && pwd)
py=/usr/bin/python3
mkdir -p "$out"
export LP_NUM_THREADS=1 OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
start=$(date +%s)
"$py" "$here/digits.py" --out "$out" --seed "$seed" 2>&1 | tee "$out/digits.log" &
a=$!
( "$py" "$here/faces.py" --out "$out" --seed "$seed" 2>&1 | tee "$out/faces.log" \
  && "$py" "$here/rendered.py" --out "$out" --seed "$seed" 2>&1 | tee "$out/rendered.log" ) &
b=$!
rc=0
wait $a || rc=1
wait $b || rc=1
(( rc == 0 )) || { echo "drlim: an experiment failed (logs in $out)" >&2; exit 1; }
wall=$(( $(date +%s) - start ))
"$py" "$here/report.py" "$out" --wall "$wall" > "$out/drlim.md"
echo "drlim: wrote $out/drlim.md and the plots in $out/ (${wall} s wall)"
