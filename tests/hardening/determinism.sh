#!/bin/sh
# Determinism (docs/hardening.md): a CPU chapter renders the same image, bit for bit, with
# --threads 1, 2 and 7, and twice with 7.  Images are EXR (float) and compared pixel by pixel
# with images_identical; the PNGs of --threads 1 and 7 are compared byte for byte with cmp.
# To show the check can fail, a render from a camera turned by 0.5 degree must differ.
#   sh determinism.sh CHAPTER_BINARY IMAGES_IDENTICAL WORK_DIR CT_PATH [OPTION ...]
# OPTIONs (a ray function, --shade, ...) go to every render.
# The CT is used when it exists, else the built-in shepp-logan:64.
set -u
. "$(dirname "$0")/lib.sh"
CHAPTER=$1 IDENTICAL=$2 WORK=$3 CT=$4
shift 4
OPTIONS="$*"   # words without spaces, split again below
fresh_dir "$WORK"
VOLUME=shepp-logan:64
[ -f "$CT" ] && VOLUME=$CT
# 97 x 61: odd sizes, so 2 and 7 threads share the rows unevenly.
AZIMUTH=30
render() {  # render NAME.EXT --threads N
  out="$WORK/$1"; shift
  "$CHAPTER" --volume "$VOLUME" --width 97 --height 61 --azimuth "$AZIMUTH" --elevation 20 --out "$out" $OPTIONS "$@" \
    > /dev/null 2> "$WORK/stderr.txt" || fail "render $out failed: $(cat "$WORK/stderr.txt")"
}
render t1.exr --threads 1
render t2.exr --threads 2
render t7.exr --threads 7
render t7_again.exr --threads 7
render t1.png --threads 1
render t7.png --threads 7
for other in t2 t7 t7_again; do
  "$IDENTICAL" "$WORK/t1.exr" "$WORK/$other.exr" || fail "$other.exr differs from t1.exr ($VOLUME)"
done
cmp "$WORK/t1.png" "$WORK/t7.png" || fail "t7.png differs from t1.png"
AZIMUTH=30.5
render turned.exr --threads 7
"$IDENTICAL" "$WORK/t1.exr" "$WORK/turned.exr" > /dev/null
[ $? -eq 1 ] || fail "images_identical did not see the turned camera's image differ"
echo "$(basename "$CHAPTER") $OPTIONS: identical for --threads 1, 2, 7, 7 ($VOLUME)"
