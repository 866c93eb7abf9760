#!/bin/sh
# Set-up shared by the README's two commands: Debian packages, configure, build, the CT.
# Running it again is quick: each step checks what is already done.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"

# ---- 1. Debian packages (Debian 12) -------------------------------------------------------------
PACKAGES="build-essential cmake ninja-build pkg-config git zlib1g-dev libgtest-dev libcli11-dev
libglm-dev libglfw3-dev libosmesa6-dev libgl-dev libopenimageio-dev openimageio-tools
xvfb xauth python3
pandoc libjs-mathjax chromium fonts-dejavu-core"
missing=""
for p in $PACKAGES; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
    echo "setup: installing Debian packages:$missing"
    if [ "$(id -u)" -eq 0 ]; then SUDO=""; elif command -v sudo >/dev/null; then SUDO="sudo"; else
        echo "setup: need root or sudo to install:$missing" >&2; exit 1; fi
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
fi

# ---- 2. the CT (not committed): data/cranium/cranium.nhdr ---------------------------------------
sh "$ROOT/data/get_cranium.sh"

# ---- 3. configure and build (the release preset) ------------------------------------------------
if [ ! -f build/release/CMakeCache.txt ]; then
    cmake --preset release
fi
cmake --build --preset release -j "$(nproc)"
