#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each, starting from a copy of its seed
# corpus in fuzz/corpus/<target>/. Exits non-zero if a fuzzer finds a crash, a leak, UB or a broken
# invariant; the reproducer is left under the printed work directory.
#   scripts/run_fuzzers.sh 60                   # one minute each
#   scripts/run_fuzzers.sh --runs 10000000      # the campaign: ten million executions each
#   KEEP_CORPUS=1 scripts/run_fuzzers.sh ...    # merge what grew into fuzz/corpus (minimised)
#   TARGETS=log_reader BUILD_DIR=build-fuzz JOBS=1 scripts/run_fuzzers.sh 600
#   FUZZ_ARGS=-max_len=1024 scripts/run_fuzzers.sh ...   # more libFuzzer flags
set -euo pipefail
if [ "${1:-}" = "--runs" ]; then
  limit=(-runs="${2:?usage: scripts/run_fuzzers.sh --runs N}")
else
  limit=(-max_total_time="${1:?usage: scripts/run_fuzzers.sh SECONDS | --runs N}")
fi
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build-fuzz}
jobs=${JOBS:-1}
read -r -a targets <<< "${TARGETS:-stream_parser log_reader mavlink_parser text_readers}"

CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja \
  -DPIPESCAN_FUZZ=ON -DPIPESCAN_TESTS=OFF -DPIPESCAN_BENCH=OFF >/dev/null
ninja -C "$build" -j "$jobs" "${targets[@]/#/fuzz_}"

work=$(mktemp -d "${TMPDIR:-/tmp}/pipescan-fuzz.XXXXXX")
status=0
for t in "${targets[@]}"; do
  mkdir -p "$work/$t/corpus" "$work/$t/artifacts"
  cp "$root/fuzz/corpus/$t/"* "$work/$t/corpus/"
  echo "== fuzz_$t ${limit[*]} (work dir $work/$t)"
  start=$(date +%s)
  if ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/fuzz/fuzz_$t" "${limit[@]}" ${FUZZ_ARGS:-} -print_final_stats=1 -artifact_prefix="$work/$t/artifacts/" \
    "$work/$t/corpus" >"$work/$t/log.txt" 2>&1; then
    echo "   $(($(date +%s) - start)) s"
    grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb)" \
      "$work/$t/log.txt" || true
    grep -Eo "cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9]+[a-zA-Z]*" "$work/$t/log.txt" | tail -1 || true
    if [ -n "${KEEP_CORPUS:-}" ]; then
      mkdir -p "$work/$t/merged"
      "$build/fuzz/fuzz_$t" -merge=1 "$work/$t/merged" "$root/fuzz/corpus/$t" "$work/$t/corpus" \
        >"$work/$t/merge.txt" 2>&1
      # The named seeds (make_corpus.py, reproducers) stay; the merged units replace the hashed ones.
      find "$root/fuzz/corpus/$t" -regextype egrep -regex '.*/[0-9a-f]{40}' -delete
      cp "$work/$t/merged/"* "$root/fuzz/corpus/$t/"
      echo "   corpus kept: $(ls "$root/fuzz/corpus/$t" | wc -l) files"
    fi
  else
    echo "fuzz_$t FAILED; last lines of $work/$t/log.txt:" >&2
    tail -40 "$work/$t/log.txt" >&2
    ls -l "$work/$t/artifacts/" >&2 || true
    status=1
  fi
done
if [ "$status" -eq 0 ]; then rm -rf "$work"; fi
exit "$status"
