#!/bin/sh
# The whole test suite again under AddressSanitizer + UndefinedBehaviorSanitizer (the debug-asan
# preset, docs/hardening.md "Sanitizers"); .ci/run runs it after the README's test command.
# Same set-up as scripts/test_all.sh; ctest options pass through, e.g. scripts/test_asan.sh -L unit
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
sh "$ROOT/scripts/setup.sh"
cd "$ROOT"
cmake --preset debug-asan
cmake --build --preset debug-asan -j "$(nproc)"
ctest --preset debug-asan -j "$(nproc)" "$@"
