#!/bin/sh
# One command for the VTK comparison (docs/benchmarks.md): set up, measure, chart.
#   sh bench/run.sh [compare_vtk.py options...]     e.g.  sh bench/run.sh --steps 0.4785156,1.0 --accuracy
# Installs what is missing (scripts/setup.sh, then python3-vtk9 xvfb python3-matplotlib python3-numpy),
# runs bench/compare_vtk.py (bench/results/vtk_compare.md and .jsonl) and bench/plot_vtk_compare.py
# (docs/images/bench_vtk_compare.png).
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
sh "$ROOT/scripts/setup.sh"
missing=""
for p in python3-vtk9 xvfb python3-matplotlib python3-numpy; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
    echo "bench: installing Debian packages:$missing"
    if [ "$(id -u)" -eq 0 ]; then SUDO=""; elif command -v sudo >/dev/null; then SUDO="sudo"; else
        echo "bench: need root or sudo to install:$missing" >&2; exit 1; fi
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
fi
cd "$ROOT"
# Debian's interpreter: it is the one python3-vtk9 and python3-matplotlib are installed for.
status=0
/usr/bin/python3 bench/compare_vtk.py "$@" || status=$?
/usr/bin/python3 bench/plot_vtk_compare.py
exit "$status"
