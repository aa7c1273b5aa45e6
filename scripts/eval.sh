#!/usr/bin/env bash
# eval.sh - the feature extractors of seed figure 6.2 against simulator ground
# truth on held-out worlds, and the classifier against its own stereo labels
# (seed figure 6.3); the protocol of seed section 6.1 with the simulator's
# pixel-exact classes in place of hand-labelled frames.
#
# Held-out worlds: seeds 9001 meadow, 9002 forest, 9003 scrub, 9004 park,
# 9005 hills (every trained weight was fitted on worlds with seeds < 9000),
# the default course from its start, EVAL_FRAMES 2 Hz frames, both eyes,
# 512x384.  For every world and extractor, lrv-replay with online learning
# (its default), plus the fixed extractor with --fixed-w0 (the default
# weights W0 only, no online learning); the stereo labels' own error comes
# from the same runs (the supervisor does not depend on the features).  Then
# scripts/eval_report.py writes OUT/eval.md (error overall, by world and by
# distance band, with the frame-eyes and pixels behind every figure) and the
# plots OUT/fig-*.png.
#
# Logs are recorded into OUT/logs/ and reused when present with the same
# description and frame count (delete OUT/logs/ after an lrv-sim change).  A
# log missing there is taken from EVAL_REUSE (hard link, else copy) only when its
# description, frame and record counts match and its first frame, rendered
# afresh, is byte-identical (images, ground truth, first pose); otherwise it
# is rendered.  OUT/runs/ is emptied first, so the report never mixes runs of
# different invocations.  Runs are independent, EVAL_JOBS at a time.  A failed
# run is reported with its stderr tail, the others go on, the report is
# written with what finished (missing runs marked), and the script exits 1.
#
# usage: scripts/eval.sh [OUT]           (default OUT build/eval)
#   env EVAL_FRAMES      frames per log (default 40: 20 s at 2 Hz, ~19 m)
#       EVAL_EXTRACTORS  online extractors, lrv-replay --features names, in
#                        report order (default "rbf cnn ae ae-ft drlim drlim-ft");
#                        LABEL=FEATURES runs --features FEATURES under the
#                        label LABEL (e.g. "rbf cnn=conv" with an older lrv-replay)
#       EVAL_FIXED       extractor also run with --fixed-w0 (default drlim-ft;
#                        LABEL=FEATURES as above; empty: none)
#       EVAL_JOBS        runs at a time (default 2; the machine has 2 cores)
#       EVAL_REUSE       where finished logs may be taken from
#                        (default build/replaycheck/logs; empty: never)
#       BIN              the programs (default build/bin)
set -euo pipefail
if [ "${1:-}" = -h ] || [ "${1:-}" = --help ]; then
    sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"
    exit 0
fi
OUT=${1:-build/eval}
FRAMES=${EVAL_FRAMES:-40}
read -r -a EXTRACTORS <<< "${EVAL_EXTRACTORS:-rbf cnn ae ae-ft drlim drlim-ft}"
FIXED=${EVAL_FIXED-drlim-ft}
JOBS=${EVAL_JOBS:-2}
REUSE=${EVAL_REUSE-build/replaycheck/logs}
BIN=${BIN:-build/bin}
HERE=$(dirname "$0")
BIOMES=(meadow forest scrub park hills)
declare -A SEED=([meadow]=9001 [forest]=9002 [scrub]=9003 [park]=9004 [hills]=9005)

die() { echo "eval: $*" >&2; exit 1; }
[[ $FRAMES =~ ^[1-9][0-9]*$ ]] || die "EVAL_FRAMES must be a positive integer, not '$FRAMES'"
[[ $JOBS =~ ^[1-9][0-9]*$ ]] || die "EVAL_JOBS must be a positive integer, not '$JOBS'"
[ ${#EXTRACTORS[@]} -gt 0 ] || die "EVAL_EXTRACTORS is empty"
for p in lrv-sim lrv-log lrv-replay; do
    [ -x "$BIN/$p" ] || die "no $BIN/$p (make all first, or set BIN)"
done
# Before anything slow: the report's python modules.
/usr/bin/python3 "$HERE/eval_report.py" --check-deps || exit 1

# The runs: "label features mode" (mode online or fixed); labels unique.
RUNSPEC=()
declare -A seen=()
add_spec() { # $1 LABEL[=FEATURES], $2 mode
    local label=${1%%=*} feat=${1#*=}
    [[ $label =~ ^[a-z0-9][a-z0-9-]*$ && $feat =~ ^[a-z0-9][a-z0-9-]*$ ]] ||
        die "bad extractor '$1' (LABEL or LABEL=FEATURES, lower-case letters, digits, '-')"
    [[ $label != *-fixed ]] || die "extractor label '$label' must not end in -fixed"
    [ -z "${seen[$label-$2]:-}" ] || die "extractor '$label' given twice"
    seen[$label-$2]=1
    RUNSPEC+=("$label $feat $2")
}
for e in "${EXTRACTORS[@]}"; do add_spec "$e" online; done
[ -z "$FIXED" ] || add_spec "$FIXED" fixed

# Does lrv-replay take every --features name?  It parses its options before
# it opens the log, so an empty "log" tells a refused name from a taken one.
declare -A probed=()
for s in "${RUNSPEC[@]}"; do
    read -r label feat mode <<< "$s"
    [ -z "${probed[$feat]:-}" ] || continue
    probed[$feat]=1
    probe=$("$BIN/lrv-replay" /dev/null --features "$feat" --quiet 2>&1) || true
    if ! grep -q "not an lrv log" <<< "$probe"; then
        echo "eval: $BIN/lrv-replay refuses --features $feat (extractor '$label'):" >&2
        sed 's/^/    /' <<< "$probe" >&2
        exit 1
    fi
done

mkdir -p "$OUT/logs" "$OUT/runs"
rm -f "$OUT/runs/"*.json "$OUT/runs/"*.json.tmp "$OUT/runs/"*.txt "$OUT/runs/"*.err "$OUT/runs/"*.status \
    "$OUT/manifest.tsv" "$OUT/headline.txt" "$OUT/eval.md" "$OUT/"fig-*.png
t_start=$(date +%s)
recorded=0
reused=0

# lrv-log info facts of a log: "description|stereo records|ground-truth records|bad|missing".
log_facts() {
    "$BIN/lrv-log" info "$1" 2>/dev/null | awk '
        /^description/ { sub(/^description +/, ""); d = $0 }
        /^records/     { bad = $4; miss = $6 }
        $1 == "stereo" { s = $2 }
        $1 == "ground-truth" { g = $2 }
        END { printf "%s|%s|%s|%s|%s\n", d, s, g, bad, miss }'
}
# A log as this script records it: $1 log, $2 description; .driven beside it.
log_ok() {
    [ -s "$1" ] && [ -s "$1.driven" ] || return 1
    [ "$(log_facts "$1")" = "$2|$((2 * FRAMES))|$((2 * FRAMES))|0|0" ]
}
# $1 the log elsewhere, $2 its name; lrv-sim options after: is its first frame
# what this lrv-sim renders now?
first_frame_same() {
    local src=$1 name=$2 tmp f
    shift 2
    tmp="$OUT/logs/.verify-$name"
    rm -rf "$tmp"
    mkdir -p "$tmp"
    "$BIN/lrv-sim" log "$@" --frames 1 --no-low-res -o "$tmp/one.lrv" 2> "$tmp/sim.txt" &&
        "$BIN/lrv-log" extract "$tmp/one.lrv" --png "$tmp/one" --max 1 > /dev/null 2>&1 &&
        "$BIN/lrv-log" extract "$src" --png "$tmp/src" --max 1 > /dev/null 2>&1 || {
        rm -rf "$tmp"
        return 1
    }
    local n=0
    for f in "$tmp"/one/stereo_*_f000000_* "$tmp"/one/gt_*_f000000_*; do
        [ -e "$f" ] || continue
        cmp -s "$f" "$tmp/src/${f##*/}" || { rm -rf "$tmp"; return 1; }
        n=$((n + 1))
    done
    # header and first pose of poses.csv
    [ "$(head -2 "$tmp/one/poses.csv")" = "$(head -2 "$tmp/src/poses.csv")" ] || n=0
    rm -rf "$tmp"
    [ "$n" -ge 4 ]
}

# A log of FRAMES frames of biome $1 (reused, taken from REUSE, or rendered).
record() {
    local b=$1 seed=${SEED[$1]}
    local name="$b-$seed" log="$OUT/logs/$b-$seed.lrv"
    local desc="lrv-sim $b seed $seed course default"
    local opts=(--biome "$b" --seed "$seed" --course default)
    if log_ok "$log" "$desc"; then return 0; fi
    rm -f "$log" "$log.driven"
    local src="$REUSE/$name.lrv"
    if [ -n "$REUSE" ] && log_ok "$src" "$desc"; then
        echo "eval: checking $src (first frame rendered afresh) ..." >&2
        if first_frame_same "$src" "$name" "${opts[@]}"; then
            ln -f "$src" "$log" 2> /dev/null || cp "$src" "$log"
            cp "$src.driven" "$log.driven"
            [ ! -e "$src.sim.txt" ] || cp "$src.sim.txt" "$log.sim.txt"
            echo "eval: $name: reusing $src ($FRAMES frames, same description, first frame byte-identical)" >&2
            reused=$((reused + 1))
            return 0
        fi
        echo "eval: $name: $src differs from what lrv-sim renders now: rendering" >&2
    fi
    echo "eval: recording $name ($FRAMES frames) ..." >&2
    recorded=$((recorded + 1))
    "$BIN/lrv-sim" log "${opts[@]}" --frames "$FRAMES" --no-low-res -o "$log.tmp" 2> "$log.sim.txt" || {
        cat "$log.sim.txt" >&2
        return 1
    }
    sed -n 's/.* \([0-9.]*\) m driven.*/\1/p' "$log.sim.txt" | tail -1 > "$log.driven"
    mv "$log.tmp" "$log"
}

for b in "${BIOMES[@]}"; do
    record "$b"
done
t_logs=$(date +%s)

# Every run: "biome label features mode name".
RUNS=()
for b in "${BIOMES[@]}"; do
    for s in "${RUNSPEC[@]}"; do
        read -r label feat mode <<< "$s"
        name="$b-$label"
        [ "$mode" = online ] || name="$name-fixed"
        RUNS+=("$b $label $feat $mode $name")
        printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$b" "${SEED[$b]}" "$label" "$feat" "$mode" >> "$OUT/manifest.tsv"
    done
done
N=${#RUNS[@]}

# One run, in the background: OUT/runs/NAME.{json,txt,err,status}.
run_one() {
    local b=$1 feat=$3 mode=$4 name=$5 rc=0 t0 t1
    local args=(--features "$feat" --quiet --json "$OUT/runs/$name.json.tmp")
    [ "$mode" = online ] || args+=(--fixed-w0)
    t0=$(date +%s.%N)
    "$BIN/lrv-replay" "$OUT/logs/$b-${SEED[$b]}.lrv" "${args[@]}" > "$OUT/runs/$name.txt" 2> "$OUT/runs/$name.err" || rc=$?
    t1=$(date +%s.%N)
    if [ "$rc" -eq 0 ] && [ -s "$OUT/runs/$name.json.tmp" ]; then
        mv "$OUT/runs/$name.json.tmp" "$OUT/runs/$name.json"
    elif [ "$rc" -eq 0 ]; then
        rc=99   # exit 0 but no JSON
    fi
    echo "$rc $(awk -v a="$t0" -v z="$t1" 'BEGIN { printf "%.1f", z - a }')" > "$OUT/runs/$name.status"
}

echo "eval: $N runs ($((N / ${#BIOMES[@]})) per world), $JOBS at a time ..." >&2
declare -A job_run=()
done_n=0
failed=()
finish_one() {
    local pid rc st secs i
    wait -n -p pid || true
    i=${job_run[$pid]}
    unset "job_run[$pid]"
    read -r b label feat mode name <<< "${RUNS[$i]}"
    done_n=$((done_n + 1))
    st=$(cat "$OUT/runs/$name.status" 2> /dev/null || echo "98 ?")
    read -r rc secs <<< "$st"
    local what="$b $label"
    [ "$label" = "$feat" ] || what="$what (--features $feat)"
    if [ "$rc" -eq 0 ]; then
        err=$(/usr/bin/python3 -c 'import json,sys; print("%.1f%%" % (100 * json.load(open(sys.argv[1]))["error_overall"]))' \
            "$OUT/runs/$name.json" 2> /dev/null || echo "?")
        echo "eval: [$done_n/$N] $what $mode ... $secs s, error $err" >&2
    else
        echo "eval: [$done_n/$N] $what $mode ... FAILED (exit $rc) after $secs s; $OUT/runs/$name.err ends:" >&2
        tail -n 8 "$OUT/runs/$name.err" | sed 's/^/    /' >&2
        failed+=("$name")
    fi
}
for i in "${!RUNS[@]}"; do
    while [ ${#job_run[@]} -ge "$JOBS" ]; do finish_one; done
    read -r b label feat mode name <<< "${RUNS[$i]}"
    run_one "$b" "$label" "$feat" "$mode" "$name" &
    job_run[$!]=$i
done
while [ ${#job_run[@]} -gt 0 ]; do finish_one; done
t_end=$(date +%s)

facts="$((t_end - t_start)) s on this machine ($((t_logs - t_start)) s for the logs: $recorded recorded, $reused taken from $REUSE; $((t_end - t_logs)) s for $N runs, $JOBS at a time)"
rc=0
/usr/bin/python3 "$HERE/eval_report.py" "$OUT" --frames "$FRAMES" --facts "$facts" || rc=$?
if [ "$rc" -ne 0 ]; then
    die "eval_report.py failed (exit $rc)"
fi
plots=$(find "$OUT" -maxdepth 1 -name 'fig-*.png' | sort | tr '\n' ' ')
echo "eval: table $OUT/eval.md; plots ${plots:-none}" >&2
cat "$OUT/headline.txt" >&2
if [ ${#failed[@]} -gt 0 ]; then
    die "${#failed[@]} of $N runs failed: ${failed[*]} (the report has what finished; see $OUT/runs/*.err)"
fi
