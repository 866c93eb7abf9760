#!/bin/sh
# Writes DIR/cranium.nhdr (a detached NRRD header) and DIR/matrix.dat (the voxels), the CT the
# chapters render.  DIR defaults to this script's folder + /cranium, so it works from any cwd.
#
# The data is the "Cranium" example of InVesalius (ProMED CT 0051), packaged by Debian as
# invesalius-examples: int16 Hounsfield units, 256 x 256 x 108 voxels, x fastest, little-endian,
# 0.9570312 x 0.9570312 x 1.5 mm.  The package is downloaded and unpacked, not installed, so no
# root is needed.  Running it again when the files are already there does nothing.
#
# Usage: data/get_cranium.sh [DIR]
set -eu

NX=256; NY=256; NZ=108
DATA_BYTES=$((NX * NY * NZ * 2))   # int16: 2 bytes a voxel
DST=${1:-$(cd "$(dirname "$0")" && pwd)/cranium}
HEADER=$DST/cranium.nhdr
DATA=$DST/matrix.dat

size_of() { stat -c %s "$1" 2>/dev/null || echo 0; }

# Step 1: nothing to do if both files are there and the data has the right size.
if [ -f "$HEADER" ] && [ "$(size_of "$DATA")" -eq "$DATA_BYTES" ]; then
    echo "ok: $HEADER"
    exit 0
fi
mkdir -p "$DST"

# Step 2: find Cranium.inv3, installed or from the downloaded package.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' INT TERM
INV=/usr/share/doc/invesalius-examples/examples/Cranium.inv3
if [ ! -f "$INV" ]; then
    echo "downloading the Debian package invesalius-examples ..."
    (cd "$tmp" && apt-get download invesalius-examples >/dev/null) || {
        echo "error: 'apt-get download invesalius-examples' failed (is the Debian archive reachable?)" >&2
        exit 1
    }
    dpkg -x "$tmp"/invesalius-examples_*.deb "$tmp/pkg"
    INV=$tmp/pkg/usr/share/doc/invesalius-examples/examples/Cranium.inv3
    [ -f "$INV" ] || { echo "error: the package has no Cranium.inv3" >&2; exit 1; }
fi

# Step 3: the .inv3 is a gzip tar; take only its matrix.dat, the raw voxels.
tar -xzf "$INV" -C "$tmp" --strip-components=1 --wildcards '*/matrix.dat'
got=$(size_of "$tmp/matrix.dat")
if [ "$got" -ne "$DATA_BYTES" ]; then
    echo "error: matrix.dat is $got bytes, expected $NX x $NY x $NZ x 2 = $DATA_BYTES" >&2
    exit 1
fi
mv -f "$tmp/matrix.dat" "$DATA"

# Step 4: the header, written last so a half-finished run is never mistaken for a finished one.
cat > "$HEADER.tmp.$$" <<EOF
NRRD0004
# Cranium CT (Debian invesalius-examples, ProMED CT 0051), Hounsfield units
type: int16
dimension: 3
sizes: $NX $NY $NZ
spacings: 0.9570312 0.9570312 1.5
kinds: domain domain domain
endian: little
encoding: raw
data file: matrix.dat
EOF
mv -f "$HEADER.tmp.$$" "$HEADER"
echo "wrote $HEADER and $DATA"
