#!/bin/sh
# The README's second command: set up, then run the whole test suite (CTest).
# Pass ctest options through, e.g.  scripts/test_all.sh -L golden
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
sh "$ROOT/scripts/setup.sh"
cd "$ROOT"
ctest --preset release -j "$(nproc)" "$@"
