#!/bin/sh
# Builds the fuzz preset (clang-14, libFuzzer, ASan + UBSan) and runs every fuzz target for
# SECONDS each (default 600), JOBS at a time (default 2), from the seed corpus fuzz/corpus/TARGET.
# Each target's log, grown corpus and any crash/leak/timeout input go to build/fuzz/runs/TARGET/.
# Exits non-zero if any target reported a problem (docs/hardening.md, "Fuzzing").
#   sh fuzz/run_all.sh [SECONDS] [JOBS]
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SECONDS_EACH=${1:-600}
JOBS=${2:-2}
TARGETS="fuzz_nrrd_attached fuzz_nrrd_detached fuzz_nrrd_gzip fuzz_raw_name fuzz_transfer_function"

cd "$ROOT"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$JOBS"

RUNS="$ROOT/build/fuzz/runs"
for t in $TARGETS; do
  rm -f "$RUNS/$t/crash-"* "$RUNS/$t/leak-"* "$RUNS/$t/timeout-"* "$RUNS/$t/oom-"* "$RUNS/$t/status" "$RUNS/$t/log"
  mkdir -p "$RUNS/$t/corpus"
done

echo "fuzzing $TARGETS: $SECONDS_EACH s each, $JOBS at a time"
# One target: the grown corpus first (libFuzzer adds new inputs to the first folder), then the seeds.
printf '%s\n' $TARGETS | xargs -P "$JOBS" -I TARGET sh -c '
  "$1/build/fuzz/fuzz/TARGET" -max_total_time="$2" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$3/TARGET/" \
    "$3/TARGET/corpus" "$1/fuzz/corpus/TARGET" > "$3/TARGET/log" 2>&1
  echo "TARGET: exit $?" > "$3/TARGET/status"' sh "$ROOT" "$SECONDS_EACH" "$RUNS" || true

failed=0
for t in $TARGETS; do
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$RUNS/$t/log" | tail -n 1)
  found=$(find "$RUNS/$t" -maxdepth 1 -name 'crash-*' -o -maxdepth 1 -name 'leak-*' \
            -o -maxdepth 1 -name 'timeout-*' -o -maxdepth 1 -name 'oom-*' | wc -l)
  status=$(cat "$RUNS/$t/status" 2>/dev/null || echo "$t: did not finish")
  printf '%-24s %12s executions  %s  problem inputs: %s\n' "$t" "${runs:-?}" "$status" "$found"
  case "$status" in *"exit 0") [ "$found" -eq 0 ] || failed=1 ;; *) failed=1 ;; esac
done
if [ "$failed" -ne 0 ]; then
  echo "fuzzing found problems: see $RUNS/TARGET/log and the crash-/leak-/timeout- files there"
  exit 1
fi
echo "no crash, leak, timeout or sanitizer report"
