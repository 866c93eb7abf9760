#!/bin/sh
# Check your solution of an exercise (docs/teachers.md):
#   sh exercises/check.sh NN NAME     one exercise, e.g.  sh exercises/check.sh 01 slab_update
#   sh exercises/check.sh NN          all of chapter NN's exercises
# Builds what the check needs in build/release (or $VR_BUILD_DIR) and runs it.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
if [ $# -lt 1 ] || [ $# -gt 2 ]; then
    echo "usage: sh exercises/check.sh NN [NAME]   (the list: python3 exercises/exercise.py list)" >&2
    exit 2
fi
chapter=$1
known=$(python3 exercises/exercise.py list --chapter "$chapter" | awk '{print $2}')
if [ -z "$known" ]; then
    echo "check.sh: chapter $chapter has no exercises (python3 exercises/exercise.py list)" >&2
    exit 2
fi
names=${2:-$known}
for name in $names; do
    if ! echo "$known" | grep -qx "$name"; then
        echo "check.sh: chapter $chapter has no exercise '$name'; it has:" $known >&2
        exit 2
    fi
done

BUILD=${VR_BUILD_DIR:-build/release}
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    if [ "$BUILD" = build/release ]; then cmake --preset release; else
        cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release; fi
fi
status=0
for name in $names; do
    cmake --build "$BUILD" --target "exercise-$chapter-$name"
    if ctest --test-dir "$BUILD" -R "^exercise\.$chapter\.$name\$" --output-on-failure; then
        echo "PASS: exercise $chapter $name"
    else
        echo "NOT YET: exercise $chapter $name (the output above says what differs)"
        status=1
    fi
done
exit $status
