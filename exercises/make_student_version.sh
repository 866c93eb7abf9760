#!/bin/sh
# The student version of the repository for one chapter (docs/teachers.md):
#   sh exercises/make_student_version.sh NN OUTDIR
# copies the repository (what git tracks, and new files it does not ignore; no build/, no CT)
# into the new folder OUTDIR with chapter NN's exercise regions replaced by a TODO and a stub,
# refreshes the pages' code quotes to match, and leaves out the teacher's notes.
set -eu
if [ $# -ne 2 ]; then
    echo "usage: sh exercises/make_student_version.sh NN OUTDIR   (chapters: python3 exercises/exercise.py list)" >&2
    exit 2
fi
exec python3 "$(dirname "$0")/exercise.py" student --chapter "$1" --out "$2"
