#!/bin/sh
# The README's first command: set up, then render every chapter into out/.
# Each chapter lists its renders in chapters/NN_name/renders.txt, one per line:
#   IMAGE_NAME  OPTIONS...        (the chapter's program runs with OPTIONS --out out/IMAGE_NAME)
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
sh "$ROOT/scripts/setup.sh"
cd "$ROOT"
mkdir -p out
for dir in chapters/[0-9][0-9]_*/; do
    chapter=$(basename "$dir")
    program="build/release/chapters/$chapter/ch$chapter"
    [ -x "$program" ] || { echo "render: $program was not built" >&2; exit 1; }
    [ -f "$dir/renders.txt" ] || continue
    grep -v '^[[:space:]]*\(#\|$\)' "$dir/renders.txt" | while read -r name options; do
        echo "render: $chapter -> out/$name"
        # shellcheck disable=SC2086  (options are words on purpose)
        "$program" $options --out "out/$name"
    done
done
echo "render: done; the images are in $ROOT/out/"
ls -1 out
