#!/usr/bin/env bash
# fuzz.sh - build the libFuzzer targets with clang (ASan + UBSan) and run each
# for FUZZ_SECONDS (default 60), from a seed corpus of valid logs.  Reports
# executions and crashes per target; exit status 1 if any target crashed.
set -uo pipefail
secs=${FUZZ_SECONDS:-60}
out=build/fuzz
mkdir -p "$out"
cflags="-std=c11 -g -O1 -Wall -Wextra -Werror -DLRV_FLIGHT -D_POSIX_C_SOURCE=200809L -D_FILE_OFFSET_BITS=64 -Ikernels -Isrc -Iplatform"
# the flight kernels and the portable log library, as the Makefile builds them
libsrc=()
for f in kernels/*.c platform/log/*.c; do [[ $f == *_main.c ]] || libsrc+=("$f"); done
set -e
clang $cflags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  tests/fuzz/fuzz_log_reader.c "${libsrc[@]}" -o "$out/fuzz_log_reader" -lzstd -lm
clang $cflags tests/fuzz/gen_corpus.c "${libsrc[@]}" -o "$out/gen_corpus" -lzstd -lm
set +e
crashed=0
for target in fuzz_log_reader; do
  corpus="$out/corpus_$target"; mkdir -p "$corpus" "$out/crashes"
  "$out/gen_corpus" "$corpus"
  echo "fuzz: $target for ${secs}s (corpus $corpus)"
  "$out/$target" -max_total_time="$secs" -print_final_stats=1 -rss_limit_mb=2048 \
      -timeout=10 -artifact_prefix="$out/crashes/$target-" "$corpus" >"$out/$target.log" 2>&1
  rc=$?
  execs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$out/$target.log" | grep -oE '[0-9]+$')
  ncrash=$(ls "$out/crashes/" 2>/dev/null | grep -c "^$target-")
  printf 'fuzz: %s: %s executions in %ss, %d crash file(s), exit %d\n' \
      "$target" "${execs:-?}" "$secs" "$ncrash" "$rc"
  if (( rc != 0 || ncrash > 0 )); then
    crashed=1
    grep -E 'ERROR|SUMMARY|crash-|runtime error' "$out/$target.log" | head -10 | sed 's/^/    /'
  fi
done
exit $crashed
