#!/usr/bin/env bash
# courses.sh - the seed's figure 6.15 on held-out worlds: every course driven
# closed loop by lrv-drive with long-range vision on and off, the times,
# distances and interventions side by side, the ratios long over short, the
# map accuracy per range band, and the driven paths of both over the world's
# map.
#
# Held-out worlds: seeds 9001 meadow, 9002 forest, 9003 scrub, 9004 park,
# 9005 hills (never used for training or tuning).  Courses: the barrier and
# cul-de-sac courses of every biome and the default course of meadow and
# park (COURSES, below, or the COURSES environment variable), each with
# --long-range on and off: 24 runs, JOBS at a time.
#
# Writes OUT/courses.md (the table), OUT/runs/<run>.json and .txt (lrv-drive's
# JSON and its printed summary), OUT/paths/<world>-<course>.png (both runs'
# paths over the map) and OUT/png/<run>/ (lrv-drive's figures every PNG_EVERY
# slow frames).  A run whose JSON is already there is not driven again
# (delete OUT/runs to start over).
#
# usage: scripts/courses.sh [OUT]
#   env COURSES      "biome:course ..." (default: the 12 courses above)
#       JOBS         runs at a time (default 2: one per core; each lrv-drive
#                    renders with LP_NUM_THREADS=1)
#       TIME_LIMIT   simulated seconds per run (default 600)
#       PNG_EVERY    slow frames between figures (default 40; 0: none)
#       BIN          (default build/bin)
# Ctrl-C or an error stops the runs this script started (by their PIDs).
set -euo pipefail
OUT=${1:-build/courses}
JOBS=${JOBS:-2}
TIME_LIMIT=${TIME_LIMIT:-600}
PNG_EVERY=${PNG_EVERY:-40}
BIN=${BIN:-build/bin}
declare -A SEED=([meadow]=9001 [forest]=9002 [scrub]=9003 [park]=9004 [hills]=9005)
DEFAULT_COURSES="meadow:barrier forest:barrier scrub:barrier park:barrier hills:barrier
meadow:cul-de-sac forest:cul-de-sac scrub:cul-de-sac park:cul-de-sac hills:cul-de-sac meadow:default park:default"
read -r -a COURSE_LIST <<< "$(echo ${COURSES:-$DEFAULT_COURSES})"

if ! [[ "$JOBS" =~ ^[1-9][0-9]*$ ]]; then echo "courses: JOBS must be a positive integer, not '$JOBS'" >&2; exit 2; fi
if ! [[ "$TIME_LIMIT" =~ ^[1-9][0-9]*$ ]]; then echo "courses: TIME_LIMIT must be whole seconds, not '$TIME_LIMIT'" >&2; exit 2; fi
if ! [[ "$PNG_EVERY" =~ ^[0-9]+$ ]]; then echo "courses: PNG_EVERY must be a whole number, not '$PNG_EVERY'" >&2; exit 2; fi
for c in "${COURSE_LIST[@]}"; do
    b=${c%%:*}
    if [ -z "${SEED[$b]:-}" ] || [ "$b" = "$c" ]; then
        echo "courses: '$c' is not biome:course with a biome of ${!SEED[*]}" >&2
        exit 2
    fi
done
[ -x "$BIN/lrv-drive" ] || { echo "courses: $BIN/lrv-drive is not built (make all)" >&2; exit 2; }
mkdir -p "$OUT/runs" "$OUT/paths" "$OUT/png"
t_start=$(date +%s)

# The runs still to drive: name biome seed course lr.
pending=()
for c in "${COURSE_LIST[@]}"; do
    b=${c%%:*}
    course=${c#*:}
    for lr in on off; do
        name="$b-${SEED[$b]}-$course-$lr"
        [ -s "$OUT/runs/$name.json" ] || pending+=("$name $b ${SEED[$b]} $course $lr")
    done
done
total=$((${#COURSE_LIST[@]} * 2))
echo "courses: ${#COURSE_LIST[@]} courses x long range on/off = $total runs, ${#pending[@]} to drive," \
     "$JOBS at a time, time limit ${TIME_LIMIT} s simulated" >&2

declare -A RUNNING=()   # pid -> run name
stop_all() {
    local pid
    for pid in "${!RUNNING[@]}"; do kill "$pid" 2> /dev/null || true; done
    for pid in "${!RUNNING[@]}"; do wait "$pid" 2> /dev/null || true; done
}
trap 'stop_all; echo "courses: stopped" >&2; exit 130' INT TERM
trap 'stop_all' EXIT

failed=0
reap() {   # waits for one run to end and reports it
    local pid rc name
    set +e
    wait -n -p pid "${!RUNNING[@]}"
    rc=$?
    set -e
    name=${RUNNING[$pid]}
    unset "RUNNING[$pid]"
    [ "$rc" -ne 0 ] || mv "$OUT/runs/$name.json.tmp" "$OUT/runs/$name.json" 2> /dev/null || true
    if [ "$rc" -ne 0 ] || [ ! -s "$OUT/runs/$name.json" ]; then
        echo "courses: $name FAILED (exit $rc), see $OUT/runs/$name.txt:" >&2
        tail -n 5 "$OUT/runs/$name.txt" >&2 || true
        failed=$((failed + 1))
    else
        echo "courses: done $name ($(( $(date +%s) - t_start )) s so far): $(grep -m1 -E 'reached|did not reach' "$OUT/runs/$name.txt" | cut -c1-160)" >&2
    fi
}

n=0
for job in "${pending[@]}"; do
    read -r name b seed course lr <<< "$job"
    while [ "${#RUNNING[@]}" -ge "$JOBS" ]; do reap; done
    n=$((n + 1))
    echo "courses: [$n/${#pending[@]}] driving $name ..." >&2
    png=()
    if [ "$PNG_EVERY" -gt 0 ]; then
        rm -rf "$OUT/png/$name" && mkdir -p "$OUT/png/$name"
        png=(--png "$OUT/png/$name" --png-every "$PNG_EVERY")
    fi
    LP_NUM_THREADS=1 "$BIN/lrv-drive" --biome "$b" --seed "$seed" --course "$course" --long-range "$lr" \
        --time-limit "$TIME_LIMIT" --quiet --json "$OUT/runs/$name.json.tmp" "${png[@]}" \
        > "$OUT/runs/$name.txt" 2>&1 &
    RUNNING[$!]=$name
done
while [ "${#RUNNING[@]}" -gt 0 ]; do reap; done
trap - EXIT

# Path plots: both runs of a course over its map.
for c in "${COURSE_LIST[@]}"; do
    b=${c%%:*}
    course=${c#*:}
    base="$OUT/runs/$b-${SEED[$b]}-$course"
    if [ -s "$base-on.json" ] && [ -s "$base-off.json" ]; then
        "$BIN/lrv-drive" --plot-paths "$OUT/paths/$b-${SEED[$b]}-$course.png" "$base-on.json" "$base-off.json" > /dev/null ||
            echo "courses: the path plot of $b $course failed" >&2
    fi
done

elapsed=$(( $(date +%s) - t_start ))
/usr/bin/python3 scripts/courses_report.py "$OUT" "$elapsed" "$JOBS" "$TIME_LIMIT" "${COURSE_LIST[@]}"
echo "courses: wrote $OUT/courses.md, path plots in $OUT/paths/ ($elapsed s for ${#pending[@]} runs, $JOBS at a time)" >&2
[ "$failed" -eq 0 ] || { echo "courses: $failed runs failed" >&2; exit 1; }
