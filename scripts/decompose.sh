#!/usr/bin/env bash
# decompose.sh - where the long-range classifier's error comes from (issue
# 15), on training-seed validation worlds only (never the held-out seeds
# 9000 and up): the window resolution (the painting's floor), the features
# and the online classifier with perfect labels, the labels' coverage (near
# to far), the stereo labels' own error, online learning against W0, the
# classifier's settings, and the painting rule; by distance band and by
# ground-truth class, with pictures of the worst frames.
#
# For every validation log (recorded here with lrv-sim when missing) it runs
#   lrv-replay                         the default loop (stereo labels)
#   lrv-replay --fixed-w0              W0 only, no online learning
#   lrv-replay --teacher oracle        ground-truth tile labels on exactly the
#                                      windows the supervisor labelled
#   lrv-replay --teacher oracle-all --label-max 1000
#                                      ground-truth labels on every window
#   lrv-replay --lr K / --decay K      the classifier's settings around the
#                                      defaults (2^-4, 2^-16)
#   lrv-supervise                      the supervisor's stereo points against
#                                      ground truth (false and missed obstacles)
# then scripts/decompose_report.py writes OUT/decompose.md and the worst
# frames' triptychs (input | stereo labels | classifier) to OUT/worst/.
#
# usage: scripts/decompose.sh [OUT]      (default build/decompose)
#   env DECOMP_WORLDS   "biome-seed ..." (default "meadow-501 forest-502
#                       scrub-503 park-504 hills-505"; seeds must be < 9000)
#       DECOMP_FRAMES   2 Hz frames per log (default 40, as make eval)
#       DECOMP_FEATURES lrv-replay --features (default: lrv-replay's default)
#       DECOMP_JOBS     runs at a time (default 2)
#       DECOMP_LOGS     where the logs are kept (default build/val/logs)
#       DECOMP_TAG      a name for this run's figures in the report
#       DECOMP_BASELINE an earlier OUT whose figures are shown beside ("before")
#       BIN             the programs (default build/bin)
set -euo pipefail
if [ "${1:-}" = -h ] || [ "${1:-}" = --help ]; then
    sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"
    exit 0
fi
OUT=${1:-build/decompose}
WORLDS=${DECOMP_WORLDS:-meadow-501 forest-502 scrub-503 park-504 hills-505}
FRAMES=${DECOMP_FRAMES:-40}
FEAT=${DECOMP_FEATURES:-}
JOBS=${DECOMP_JOBS:-2}
LOGS=${DECOMP_LOGS:-build/val/logs}
BIN=${BIN:-build/bin}
HERE=$(dirname "$0")
die() { echo "decompose: $*" >&2; exit 1; }
for p in lrv-sim lrv-replay lrv-supervise; do [ -x "$BIN/$p" ] || die "no $BIN/$p (make all first)"; done
/usr/bin/python3 "$HERE/eval_report.py" --check-deps || exit 1
mkdir -p "$LOGS" "$OUT/runs" "$OUT/png"
rm -f "$OUT/runs/"* "$OUT/decompose.md"
rm -rf "$OUT/png/"* "$OUT/worst"

for w in $WORLDS; do
    b=${w%-*}
    s=${w##*-}
    [[ $s =~ ^[0-9]+$ ]] || die "world '$w' is not biome-seed"
    [ "$s" -lt 9000 ] || die "seed $s is held out (9000 and up): the decomposition uses training seeds only"
    log="$LOGS/$w.lrv"
    if [ ! -s "$log" ]; then
        echo "decompose: recording $w ($FRAMES frames) ..." >&2
        LP_NUM_THREADS=1 "$BIN/lrv-sim" log --biome "$b" --seed "$s" --course default --frames "$FRAMES" \
            --no-low-res -o "$log.tmp" 2> "$log.sim.txt" || { cat "$log.sim.txt" >&2; die "lrv-sim failed"; }
        mv "$log.tmp" "$log"
    fi
done

# "name|program args" per run; the variant is the name's part after the world.
SPECS=()
feat=()
[ -z "$FEAT" ] || feat=(--features "$FEAT")
for w in $WORLDS; do
    SPECS+=("$w.stereo|replay --png $OUT/png/$w ${feat[*]:-}")
    SPECS+=("$w.fixed|replay --fixed-w0 ${feat[*]:-}")
    SPECS+=("$w.oracle|replay --teacher oracle ${feat[*]:-}")
    SPECS+=("$w.oracle-all|replay --teacher oracle-all --label-max 1000 ${feat[*]:-}")
    SPECS+=("$w.lr3|replay --lr 3 ${feat[*]:-}")
    SPECS+=("$w.lr5|replay --lr 5 ${feat[*]:-}")
    SPECS+=("$w.decay12|replay --decay 12 ${feat[*]:-}")
    SPECS+=("$w.decay20|replay --decay 20 ${feat[*]:-}")
    SPECS+=("$w.sup|supervise")
done

run_one() { # $1 spec
    local name=${1%%|*} rest=${1#*|} w
    w=${name%%.*}
    read -r -a args <<< "$rest"
    local prog=${args[0]}
    args=("${args[@]:1}")
    if [ "$prog" = supervise ]; then
        "$BIN/lrv-supervise" "$LOGS/$w.lrv" --quiet --frames "$FRAMES" --json "$OUT/runs/$name.json" \
            > "$OUT/runs/$name.txt" 2> "$OUT/runs/$name.err" || echo "$name" >> "$OUT/runs/failed"
    else
        [[ " ${args[*]} " != *" --png "* ]] || mkdir -p "$OUT/png/$w"
        "$BIN/lrv-replay" "$LOGS/$w.lrv" --quiet --frames "$FRAMES" "${args[@]}" --json "$OUT/runs/$name.json" \
            > "$OUT/runs/$name.txt" 2> "$OUT/runs/$name.err" || echo "$name" >> "$OUT/runs/failed"
    fi
}
t0=$(date +%s)
n=0
for sp in "${SPECS[@]}"; do
    while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n || true; done
    run_one "$sp" &
    n=$((n + 1))
done
wait
echo "decompose: $n runs in $(( $(date +%s) - t0 )) s" >&2
[ ! -s "$OUT/runs/failed" ] || die "failed runs: $(tr '\n' ' ' < "$OUT/runs/failed") (see $OUT/runs/*.err)"
base=()
[ -z "${DECOMP_BASELINE:-}" ] || base=(--baseline "$DECOMP_BASELINE")
/usr/bin/python3 "$HERE/decompose_report.py" "$OUT" --worlds "$WORLDS" --tag "${DECOMP_TAG:-}" "${base[@]}"
rm -rf "$OUT/png"
echo "decompose: $OUT/decompose.md, worst frames in $OUT/worst/" >&2
