#!/bin/sh
# Resource limits end to end (docs/hardening.md, "Resource limits"), each under `ulimit -v`:
#   huge_header      a header claiming 2e15 bytes is refused before anything is allocated;
#   short_claim      with VR_MAX_VOLUME_BYTES raised, a short raw file claiming 3 GiB is refused
#                    as "data shorter" (its length is checked before allocating), not as out of memory;
#   volume_too_big   with VR_MAX_VOLUME_BYTES raised, a gzip file claiming 8 GiB fails cleanly:
#                    "out of memory allocating ..." (std::bad_alloc caught in the reader);
#   image_too_big    an 8192 x 8192 image (1 GiB of float RGBA) fails cleanly: std::bad_alloc
#                    caught by run_chapter (common/cli.cpp);
# each: exit status 1, one line on stderr naming the file (or the failure), no image written.
#   sh resource_limits.sh CHAPTER_BINARY WORK_DIR CASE
set -u
. "$(dirname "$0")/lib.sh"
CHAPTER=$1 WORK=$2 CASE=$3
fresh_dir "$WORK"
sanitized "$CHAPTER" && skip "built with AddressSanitizer, which cannot run under ulimit -v"
export MALLOC_ARENA_MAX=2   # fewer per-thread malloc arenas: less address space reserved

# The tightest limit (KiB) under which a tiny render still works: the shared libraries, their
# thread pools and our code fit, and any large allocation does not (the margin is < 128 MiB).
# (Below the baseline the libraries' own start-up aborts: that is what the probe finds.)
probe() {
  (ulimit -v "$1" && exec "$CHAPTER" --volume sphere:8 --width 16 --height 16 --threads 2 \
     --out "$WORK/probe.png") > /dev/null 2>&1
}
LIMIT_KB=
for mib in 384 512 640 768 896 1024 1152 1280 1408 1536 1792 2048 2560 3072; do
  if { probe $((mib * 1024)); } 2> /dev/null; then LIMIT_KB=$((mib * 1024)); break; fi
done
rm -f "$WORK/probe.png"
[ -n "$LIMIT_KB" ] || skip "even a 16 x 16 render needs more than 3 GiB of address space here"
echo "ulimit -v $LIMIT_KB (KiB)"

header() { printf 'NRRD0004\ntype: %s\ndimension: 3\nsizes: %s\nencoding: %s\n\n' "$1" "$2" "$3"; }
VOLUME="$WORK/volume.nrrd"
set -- --volume "$VOLUME"
case $CASE in
  huge_header)    header int16 "100000 100000 100000" raw > "$VOLUME"; printf '\001\002' >> "$VOLUME"
                  EXPECT="exceeds the limit" ;;
  short_claim)    header uint8 "2048 1024 1536" raw > "$VOLUME"; printf '\001\002\003\004' >> "$VOLUME"
                  export VR_MAX_VOLUME_BYTES=10000000000000000; EXPECT="data shorter than sizes x type" ;;
  volume_too_big) header uint16 "2048 2048 1024" gzip > "$VOLUME"
                  printf '\001\002\003\004\005\006\007\010' | gzip -c >> "$VOLUME"
                  export VR_MAX_VOLUME_BYTES=10000000000000000; EXPECT="out of memory allocating 8589934592 bytes" ;;
  image_too_big)  VOLUME=sphere:8; set -- --volume sphere:8 --width 8192 --height 8192; EXPECT="bad_alloc" ;;
  *)              fail "unknown case '$CASE'" ;;
esac

(ulimit -v "$LIMIT_KB"; exec "$CHAPTER" "$@" --threads 2 --out "$WORK/out.png") \
  > "$WORK/stdout.txt" 2> "$WORK/stderr.txt"
rc=$?
echo "$CASE: exit $rc: $(cat "$WORK/stderr.txt")"
[ "$rc" -eq 1 ] || fail "exit status $rc, expected 1"
expect_one_line_error "$rc" "$WORK/stderr.txt" "$EXPECT"
[ "$CASE" = image_too_big ] || grep -qF -- "$VOLUME" "$WORK/stderr.txt" || fail "the error does not name $VOLUME"
expect_no_images "$WORK"
