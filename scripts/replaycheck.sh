#!/usr/bin/env bash
# replaycheck.sh - the long-range slow loop against simulator ground truth on
# held-out worlds, per biome, extractor and learning mode, and its adaptation
# when the robot drives from one world (or light) into another.
#
# Held-out worlds: seeds 9001 meadow, 9002 forest, 9003 scrub, 9004 park,
# 9005 hills (training worlds have seeds < 9000: scripts/train_weights.py and
# lrv-dataset's logs), the default course from its start, both eyes, 512x384.
# For every biome, extractor (conv when lrv-replay has its trained weights,
# rbf) and mode (online learning, --fixed-w0) runs lrv-replay and collects
# the binarised error over every ground-truth pixel the pyramid reaches,
# overall and by distance band, the stereo labels' error on the pixels their
# window tiles cover, the classifier's on those same pixels, coverage, and
# the frames and pixels behind each figure.  Then adaptation runs: two logs
# replayed in order with the slow loop's state carried over (lrv-replay
# LOG1 LOG2), frames until the error is back within 1.2x of its level before
# the change and of the new world's own level.  The lighting pair drives the
# same world and route on from where the first log stopped, under another
# light (lrv-sim --light, when lrv-sim has it).
#
# Writes OUT/replaycheck.md, OUT/runs/*.json (lrv-replay --json) and a few
# triptychs OUT/png/<run>/ (every PNG_EVERY-th frame of the online runs).
# Logs are recorded into OUT/logs/ and reused when present.
#
# usage: scripts/replaycheck.sh [OUT]
#   env REPLAYCHECK_FRAMES (default 40 frames per log, 2 Hz: 20 s, ~19 m),
#       REPLAYCHECK_PNG_EVERY (default 10), BIN (default build/bin)
set -euo pipefail
OUT=${1:-build/replaycheck}
FRAMES=${REPLAYCHECK_FRAMES:-40}
PNG_EVERY=${REPLAYCHECK_PNG_EVERY:-10}
BIN=${BIN:-build/bin}
BIOMES=(meadow forest scrub park hills)
declare -A SEED=([meadow]=9001 [forest]=9002 [scrub]=9003 [park]=9004 [hills]=9005)
mkdir -p "$OUT/logs" "$OUT/runs" "$OUT/png"
t_start=$(date +%s)
recorded=0

# A log of FRAMES frames; $1 name, then lrv-sim log options.  The metres the
# robot drove are kept beside it (NAME.driven) for a log that continues it.
record() {
    local name=$1
    shift
    local log="$OUT/logs/$name.lrv"
    if [ -s "$log" ] && [ -s "$log.driven" ]; then return 0; fi
    echo "replaycheck: recording $name ($FRAMES frames) ..." >&2
    recorded=$((recorded + 1))
    "$BIN/lrv-sim" log "$@" --frames "$FRAMES" --no-low-res -o "$log.tmp" 2> "$log.sim.txt" || {
        cat "$log.sim.txt" >&2
        return 1
    }
    sed -n 's/.* \([0-9.]*\) m driven.*/\1/p' "$log.sim.txt" | tail -1 > "$log.driven"
    mv "$log.tmp" "$log"
}

for b in "${BIOMES[@]}"; do
    record "$b-${SEED[$b]}" --biome "$b" --seed "${SEED[$b]}" --course default
done

# Which extractors lrv-replay has: conv needs the trained conv weights in the build.
EXTRACTORS=()
conv_note=""
if probe=$("$BIN/lrv-replay" /dev/null --features conv --quiet 2>&1); then :; fi
if grep -q "no trained conv weights" <<< "$probe"; then
    conv_note="conv: skipped, this lrv-replay has no trained conv weights (weights/conv_sup.h, weights/w0_conv.h); it refused --features conv"
    echo "replaycheck: $conv_note" >&2
else
    EXTRACTORS+=(conv)
fi
EXTRACTORS+=(rbf)

runs=()
for b in "${BIOMES[@]}"; do
    log="$OUT/logs/$b-${SEED[$b]}.lrv"
    for f in "${EXTRACTORS[@]}"; do
        for m in online fixed; do
            name="$b-${SEED[$b]}-$f-$m"
            args=(--features "$f" --quiet --json "$OUT/runs/$name.json")
            if [ "$m" = fixed ]; then
                args+=(--fixed-w0)
            else
                rm -rf "$OUT/png/$name"
                args+=(--png "$OUT/png/$name" --png-every "$PNG_EVERY")
            fi
            echo "replaycheck: $name ..." >&2
            "$BIN/lrv-replay" "$log" "${args[@]}" > "$OUT/runs/$name.txt"
            runs+=("$name")
        done
    done
done

# Adaptation: biome crossings, and a lighting crossing of one world.
PAIRS=("meadow-9001 forest-9002" "forest-9002 meadow-9001" "scrub-9003 park-9004")
if "$BIN/lrv-sim" list 2>/dev/null | grep -q "^lights"; then
    at=$(cat "$OUT/logs/meadow-9001.lrv.driven")
    record "meadow-9001-dusk" --biome meadow --seed 9001 --course default --at "$at" --light dusk
    PAIRS+=("meadow-9001 meadow-9001-dusk")
else
    echo "replaycheck: lrv-sim has no --light: no lighting crossing" >&2
fi
adapt=()
for p in "${PAIRS[@]}"; do
    read -r a z <<< "$p"
    for f in "${EXTRACTORS[@]}"; do
        name="adapt-$a-to-$z-$f"
        echo "replaycheck: $name ..." >&2
        rm -rf "$OUT/png/$name"
        "$BIN/lrv-replay" "$OUT/logs/$a.lrv" "$OUT/logs/$z.lrv" --features "$f" --quiet \
            --json "$OUT/runs/$name.json" --png "$OUT/png/$name" --png-every "$PNG_EVERY" > "$OUT/runs/$name.txt"
        # the second world alone, from a fresh loop, for its level without the first
        name2="$z-$f-online"
        if [ ! -s "$OUT/runs/$name2.json" ]; then
            "$BIN/lrv-replay" "$OUT/logs/$z.lrv" --features "$f" --quiet --json "$OUT/runs/$name2.json" \
                > "$OUT/runs/$name2.txt"
        fi
        adapt+=("$name:$name2")
    done
done
t_end=$(date +%s)

/usr/bin/python3 - "$OUT" "$FRAMES" "$((t_end - t_start)) s on this machine, $recorded logs recorded" "$conv_note" "${runs[@]}" -- "${adapt[@]}" <<'PY'
import json, sys
out, frames, secs, conv_note = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
rest = sys.argv[5:]
k = rest.index("--")
runs, adapt = rest[:k], rest[k + 1:]
bands = ["0-12", "12-30", "30-60", "60-100", "100+"]
def pct(x): return f"{100 * x:.2f}%"
def ld(n): return json.load(open(f"{out}/runs/{n}.json"))
def fig(err, px): return f"{pct(err)} ({px})" if px else "-"
L = ["# Long-range slow loop vs simulator ground truth (held-out worlds)", "",
     f"Held-out worlds (seeds 9001 meadow, 9002 forest, 9003 scrub, 9004 park, 9005 hills; every trained weight "
     f"was fitted on worlds with seeds < 9000), the default course from its start, {frames} frames at 2 Hz per log, "
     f"both eyes, 512x384. `scripts/replaycheck.sh` regenerates this ({secs}).", ""]
if conv_note:
    L += [f"**{conv_note}.**", ""]
L += ["Error: binarised (footline, obstacle, super-obstacle = lethal) against the ground-truth class, over every "
      "ground-truth pixel (traversable or lethal, with a depth) that a pyramid window reaches, each pixel taking "
      "the class of its owning window (platform/eval/lrv_replay_eval.h); bands by the ground-truth point's "
      "horizontal range. Coverage: scored pixels / all ground-truth pixels; the 0-12 m band is mostly ground "
      "closer than the pyramid's nearest row (about 4 m), which no window reaches. Stereo labels: each labelled "
      "window's label over the central w/2 x h/2 tile of the rectangle the supervisor labelled, each pixel once; "
      "'classifier there' is the classifier on exactly those pixels. Two references on the classifier's own "
      "pixels: 'floor', every window painted with the ground-truth majority of its pixels (the least error any "
      "one-class-per-window output has under this painting), and 'all trav.', every covered pixel called "
      "traversable (the lethal share). Figures are error (pixels behind it).", "",
      "| run | frame-eyes (supervised) | GT pixels | error | coverage | " + " | ".join(bands) +
      " | stereo labels | label coverage | classifier there | floor | all trav. | ms/frame |",
      "|---|---|---:|---:|---:|" + "---:|" * len(bands) + "---:|---:|---:|---:|---:|---:|"]
for n in runs:
    j = ld(n)
    cells = [fig(j["error_by_band"][b], j["pixels_by_band"][b]) for b in bands]
    L.append(f"| {n} | {j['frames']} ({j['frames_supervised']}) | {j['gt_pixels']} | "
             f"{fig(j['error_overall'], j['pixels'])} | {pct(j['coverage'])} | " + " | ".join(cells) +
             f" | {fig(j['stereo_label_error'], j['stereo_label_pixels'])} | {pct(j['stereo_label_coverage'])} | "
             f"{pct(j['classifier_error_on_label_pixels'])} | {pct(j['error_floor'])} | "
             f"{pct(j['error_all_traversable'])} | {j['ms_per_frame_median']:.1f} |")
L += ["", "Coverage by band (classifier / stereo labels) and ground-truth pixels per band:", "",
      "| run | " + " | ".join(bands) + " |", "|---|" + "---:|" * len(bands)]
for n in runs:
    j = ld(n)
    L.append(f"| {n} | " + " | ".join(
        f"{pct(j['coverage_by_band'][b])} / {pct(j['stereo_label_coverage_by_band'][b])} of {j['gt_pixels_by_band'][b]}"
        for b in bands) + " |")
cls = ["super-ground", "ground", "footline", "obstacle", "super-obstacle"]
L += ["", "Error by painted class, classifier | stereo labels (error of pixels painted that class, pixels):", "",
      "| run | " + " | ".join(cls) + " |", "|---|" + "---:|" * len(cls)]
for n in runs:
    j = ld(n)
    L.append(f"| {n} | " + " | ".join(
        f"{fig(j['error_by_class'][c], j['pixels_by_class'][c])} / "
        f"{fig(j['stereo_label_error_by_class'][c], j['stereo_label_pixels_by_class'][c])}" for c in cls) + " |")
L += ["", "## Adaptation", "",
      "Two logs replayed in order with the slow loop's state carried over (weights, sample buffers, held plane). "
      "Level before: median error of the last 5 frames (both eyes pooled) of the first log; own level: median of "
      "the second log's last 5 frames; frames until back: frames of the second log before the first one within "
      "1.2x of the level (0: at once; 'never': not within the log); sustained: the first of 3 consecutive frames "
      "within. 'Alone' is the second log from a fresh loop (W0).", "",
      "| crossing | features | level before | first frame after | peak | own level | frames to 1.2x before (sustained) | "
      "frames to 1.2x own (sustained) | 2nd log error, carried | 2nd log error, alone |",
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
for item in adapt:
    n, n2 = item.split(":")
    j, j2 = ld(n), ld(n2)
    a = j["adaptation"][0]
    second = j["per_log"][1]
    L.append(f"| {a['from_log'].split('/')[-1][:-4]} -> {a['to_log'].split('/')[-1][:-4]} | {j['features']} | "
             f"{pct(a['pre_level'])} | {pct(a['first_error'])} | {pct(a['peak_error'])} | {pct(a['own_level'])} | "
             f"{a['frames_to_pre_level']} ({a['frames_to_pre_level_sustained']}) | "
             f"{a['frames_to_own_level']} ({a['frames_to_own_level_sustained']}) | "
             f"{fig(second['error_overall'], second['pixels'])} | {fig(j2['error_overall'], j2['pixels'])} |")
L += ["", "Per-frame error of the adaptation runs (first log | second log), %:", ""]
for item in adapt:
    n = item.split(":")[0]
    j = ld(n)
    seg = [[], []]
    for e in j["per_frame"]:
        seg[e["log"]].append("-" if e["error"] is None else f"{100 * e['error']:.0f}")
    L.append(f"- {n}: {' '.join(seg[0])} | {' '.join(seg[1])}")
open(f"{out}/replaycheck.md", "w").write("\n".join(L) + "\n")
print("\n".join(L))
PY
echo "replaycheck: wrote $OUT/replaycheck.md" >&2
