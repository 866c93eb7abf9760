#!/bin/sh
# The CPU chapters under ThreadSanitizer (the tsan preset, docs/hardening.md "Threads"):
# builds chapters 01-06 with -fsanitize=thread and runs the determinism checks (every chapter
# at --threads 1, 2 and 7, ray functions and options included) with ThreadSanitizer stopping
# at the first report, and the check that it does see a race.  .ci/run runs it after the
# sanitizer suite.  Same set-up as scripts/test_all.sh; ctest options pass through.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
sh "$ROOT/scripts/setup.sh"
cd "$ROOT"
cmake --preset tsan
cmake --build --preset tsan -j "$(nproc)"
# ThreadSanitizer needs room in the address space that some kernels' address randomisation
# takes; if it cannot start, run the tests with randomisation off for them (setarch -R).
probe_log=$(mktemp)
trap 'rm -f "$probe_log"' EXIT
RUN=""
if ! build/tsan/tests/hardening/race_on_purpose atomic > /dev/null 2> "$probe_log"; then
  if grep -q "unexpected memory mapping" "$probe_log" && setarch "$(uname -m)" -R true 2> /dev/null; then
    echo "test_tsan: ThreadSanitizer cannot start with this kernel's address randomisation; running the tests under setarch -R"
    RUN="setarch $(uname -m) -R"
  else
    echo "test_tsan: ThreadSanitizer does not start here: $(head -c 2000 "$probe_log")" >&2
    exit 1
  fi
fi
$RUN ctest --preset tsan -j "$(nproc)" "$@"
