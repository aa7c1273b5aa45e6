#!/usr/bin/env bash
# sheets.sh [OUTDIR] - one contact sheet per biome: a short log of each
# biome's barrier course (seed 2), four frames of it with their ground truth,
# and one of the lab world's wall course.
# Default OUTDIR build/sheets; the README's pictures are docs/sim/.
set -euo pipefail
out=${1:-build/sheets}
mkdir -p "$out" build/sheets
for b in meadow forest scrub park hills; do
  log=build/sheets/$b-2.lrv
  echo "sheets: $b" >&2
  build/bin/lrv-sim log --biome "$b" --seed 2 --course barrier --frames 80 --no-low-res -o "$log" 2>/dev/null
  build/bin/lrv-log sheet "$log" -o "$out/$b.png" --frames 4
done
# The lab world (the closed-loop test course; not a counted biome, so not in
# the loop above): its wall course, seed 2, whose wall the left eye sees.
log=build/sheets/lab-2.lrv
echo "sheets: lab" >&2
build/bin/lrv-sim log --biome lab --seed 2 --course wall --frames 40 --no-low-res -o "$log" 2>/dev/null
build/bin/lrv-log sheet "$log" -o "$out/lab.png" --frames 4
