#!/usr/bin/env bash
# make_datasets.sh - training datasets for scripts/train_weights.py.
#
# Records simulator logs of the training worlds (seeds 1..3 of every biome by
# default; the held-out evaluation seeds 9001.. are refused) and runs
# lrv-dataset on them, one dataset directory per biome:
#   OUT/logs/<biome>-<seed>.lrv       the logs (kept; re-used when present: the
#                                     simulator is deterministic)
#   OUT/<biome>/*.npy, meta.json      lrv-dataset's output
#
# usage: scripts/make_datasets.sh [OUT]            (default build/datasets)
# environment: BIOMES ("meadow forest scrub park hills"), SEEDS ("1 2 3"),
#   FRAMES (16, 512x384 frames per log), COURSE (default), BIN (build/bin),
#   DATASET_ARGS (extra lrv-dataset options, e.g. "--unlabelled-every 16").
set -euo pipefail

OUT=${1:-build/datasets}
BIN=${BIN:-build/bin}
BIOMES=${BIOMES:-"meadow forest scrub park hills"}
SEEDS=${SEEDS:-"1 2 3"}
FRAMES=${FRAMES:-16}
COURSE=${COURSE:-default}
DATASET_ARGS=${DATASET_ARGS:-}

for tool in lrv-sim lrv-dataset; do
    if [[ ! -x $BIN/$tool ]]; then
        echo "make_datasets: $BIN/$tool is missing (build it: make all)" >&2
        exit 1
    fi
done
for s in $SEEDS; do
    if ! [[ $s =~ ^[0-9]+$ ]]; then
        echo "make_datasets: seed '$s' is not a number" >&2
        exit 2
    fi
    if (( s >= 9000 )); then
        echo "make_datasets: seed $s is in the held-out range (9000 and up): never train on it" >&2
        exit 2
    fi
done

mkdir -p "$OUT/logs"
t0=$SECONDS
for b in $BIOMES; do
    logs=()
    for s in $SEEDS; do
        log=$OUT/logs/$b-$s.lrv
        if [[ ! -s $log ]]; then
            echo "make_datasets: recording $log ($FRAMES frames)" >&2
            "$BIN/lrv-sim" log --biome "$b" --seed "$s" --course "$COURSE" --frames "$FRAMES" --no-low-res \
                -o "$log.tmp"
            mv "$log.tmp" "$log"
        fi
        logs+=("$log")
    done
    echo "make_datasets: dataset $OUT/$b from ${logs[*]}" >&2
    # The shipped weights (weights/) were trained on footline labels from the
    # label tile's central rows (foot_rows 0, SUP_FOOT_ROWS_CENTRE), the default
    # before issue 15 moved it to the lower rows: pinned here, so that
    # `make weights` regenerates them exactly until they are retrained.
    # shellcheck disable=SC2086
    "$BIN/lrv-dataset" "${logs[@]}" -o "$OUT/$b" --quiet --set foot_rows=0 $DATASET_ARGS
done
echo "make_datasets: done in $((SECONDS - t0)) s: $(for b in $BIOMES; do printf '%s ' "$OUT/$b"; done)" >&2
