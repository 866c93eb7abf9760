#!/bin/sh
# Regenerates every golden image (or those matching a ctest -R pattern) from the current code.
# Then LOOK at each changed PNG (git status tests/golden) before committing, and say why it
# changed in the commit message.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
sh "$ROOT/scripts/setup.sh"
cd "$ROOT"
VR_UPDATE_GOLDENS=1 ctest --preset release -L golden ${1:+-R "$1"}
git status --short tests/golden
