#!/usr/bin/env bash
# ram.sh BUILD - static RAM of one eye's long-range slow loop, as Markdown.
#
# For each target with images in BUILD/<target>/ram/ (make ram-images): the
# .data, .bss and .rodata of the slow-loop image and of the baseline image
# (same main, no slow loop), their difference, and the largest objects the
# slow loop brings (nm -S).  See platform/ram/lrv_ram_image.c.
set -euo pipefail
BUILD=${1:-build}
echo "# Static RAM of one eye's slow loop"
echo
echo "size(1) of platform/ram/lrv_ram_image.c (sl_init + sl_step on the conv extractor, linked"
echo "against the flight library only) minus the same image without the slow loop.  The"
echo "image's own 512x384 stereo pair (g_pair, 1,179,648 B of .bss) is subtracted: frames are"
echo "the transport's.  .rodata (weights, tables) is flash on a flight target, listed apart."
echo
echo "| target | .data | .bss | .data + .bss | .rodata |"
echo "|---|---:|---:|---:|---:|"
found=0
for t in host aarch64 i686; do
  img=$BUILD/$t/ram/lrv_ram_image base=$BUILD/$t/ram/lrv_ram_baseline
  [[ -x $img && -x $base ]] || continue
  found=1
  sz=size
  [[ $t == host ]] || sz=$t-linux-gnu-size
  sec() { "$sz" -A "$1" | awk -v s="$2" '$1 == s {print $2}'; }
  d=$(( $(sec "$img" .data) - $(sec "$base" .data) ))
  nmt=nm
  [[ $t == host ]] || nmt=$t-linux-gnu-nm
  pair=$("$nmt" -S -t d "$img" | awk '$4 == "g_pair" {print $2 + 0}')
  b=$(( $(sec "$img" .bss) - $(sec "$base" .bss) - ${pair:-0} ))
  r=$(( $(sec "$img" .rodata) - $(sec "$base" .rodata) ))
  awk -v t="$t" -v d="$d" -v b="$b" -v r="$r" \
    'BEGIN { printf "| %s | %d | %d | %d (%.2f MiB) | %d |\n", t, d, b, d + b, (d + b) / 1048576, r }'
done
if [[ $found == 0 ]]; then
  echo "ram.sh: no images under $BUILD/*/ram/ (run make ram-images)" >&2
  exit 1
fi
echo
echo "Largest writable objects (host image):"
echo
echo '```'
nm -S --size-sort -t d "$BUILD/host/ram/lrv_ram_image" | awk '$3 ~ /^[bBdD]$/' | tail -8 |
  awk '{printf "%10d  %s %s\n", $2, $3, $4}'
echo '```'

# The navigation modules (platform/ram/lrv_ram_nav.c): each module's static
# state and output (nm -S of g_<module>_state / _out), and what the image
# holds beyond them and the baseline (the modules' own statics: none).
echo
echo "## Static RAM of each navigation module"
echo
echo "platform/ram/lrv_ram_nav.c holds each module's caller-owned state and output as one static"
echo "(nm -S); the rest is the image's .data + .bss beyond lrv_ram_image.c's baseline and those"
echo "objects: the modules keep no statics of their own, so it is libc's and libccd's few bytes."
echo "Counted once per process that runs the module: the fast loop runs in each eye."
echo
hdr="| module |"; sep="|---|"
for t in host aarch64 i686; do
  [[ -x $BUILD/$t/ram/lrv_ram_nav && -x $BUILD/$t/ram/lrv_ram_baseline ]] || continue
  hdr+=" $t state | $t output |"; sep+="---:|---:|"
done
echo "$hdr"; echo "$sep"
declare -A total_objs=()
for m in fastloop srmap hpolar lrplan srplan controller; do
  row="| $m |"
  for t in host aarch64 i686; do
    img=$BUILD/$t/ram/lrv_ram_nav
    [[ -x $img && -x $BUILD/$t/ram/lrv_ram_baseline ]] || continue
    nmt=nm
    [[ $t == host ]] || nmt=$t-linux-gnu-nm
    st=$("$nmt" -S -t d "$img" | awk -v n="g_${m}_state" '$4 == n {print $2 + 0}')
    out=$("$nmt" -S -t d "$img" | awk -v n="g_${m}_out" '$4 == n {print $2 + 0}')
    total_objs[$t]=$(( ${total_objs[$t]:-0} + ${st:-0} + ${out:-0} ))
    row+=" ${st:-?} | ${out:-?} |"
  done
  echo "$row"
done
row="| everything else (.data + .bss beyond the baseline) |"
for t in host aarch64 i686; do
  img=$BUILD/$t/ram/lrv_ram_nav base=$BUILD/$t/ram/lrv_ram_baseline
  [[ -x $img && -x $base ]] || continue
  sz=size
  [[ $t == host ]] || sz=$t-linux-gnu-size
  sec() { "$sz" -A "$1" | awk -v s="$2" '$1 == s {print $2}'; }
  rest=$(( $(sec "$img" .data) + $(sec "$img" .bss) - $(sec "$base" .data) - $(sec "$base" .bss) - ${total_objs[$t]} ))
  row+=" $rest | |"
done
echo "$row"
row="| total |"
for t in host aarch64 i686; do
  [[ -n ${total_objs[$t]:-} ]] || continue
  row+=" $(awk -v b="${total_objs[$t]}" 'BEGIN { printf "%d (%.2f MiB)", b, b / 1048576 }') | |"
done
echo "$row"
