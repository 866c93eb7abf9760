#!/bin/sh
# The ThreadSanitizer stage can fail (docs/hardening.md, "Threads"): under ThreadSanitizer,
# race_on_purpose with its sum in a std::atomic runs clean, and with a plain integer it is
# reported as a data race and exits 66.  Skipped (77) unless the program was built with
# ThreadSanitizer (the tsan preset, scripts/test_tsan.sh).
#   sh tsan_sees_a_race.sh RACE_ON_PURPOSE_BINARY
set -u
. "$(dirname "$0")/lib.sh"
PROGRAM=$1
grep -q __tsan_init "$PROGRAM" 2>/dev/null || skip "$PROGRAM is not built with ThreadSanitizer (scripts/test_tsan.sh runs this)"
log=$(mktemp) || fail "cannot make a temporary file"
trap 'rm -f "$log"' EXIT
export TSAN_OPTIONS=halt_on_error=1:exitcode=66

"$PROGRAM" atomic > /dev/null 2> "$log"
rc=$?
[ $rc -eq 0 ] || fail "the atomic sum exited $rc: $(cat "$log")"
! grep -q ThreadSanitizer "$log" || fail "ThreadSanitizer reported the atomic sum: $(cat "$log")"

"$PROGRAM" racy > /dev/null 2> "$log"
rc=$?
[ $rc -eq 66 ] || fail "the racy sum exited $rc, expected ThreadSanitizer's 66: $(head -c 2000 "$log")"
grep -q "WARNING: ThreadSanitizer: data race" "$log" || fail "no data race reported: $(head -c 2000 "$log")"
echo "ThreadSanitizer: the atomic sum clean, the plain one a data race"
