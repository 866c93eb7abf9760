#!/bin/sh
# Bad input end to end (docs/hardening.md): a chapter given a malformed volume file, or a bad
# option, exits non-zero with exactly one line on stderr naming the file (or option), prints
# nothing on stdout and writes no image and no temporary file.
#   sh bad_input.sh CHAPTER_BINARY WORK_DIR CASE
# CASE is one of the names in the `case` below; "list" prints them.
set -u
. "$(dirname "$0")/lib.sh"
CHAPTER=$1 WORK=$2 CASE=$3

FIELDS='type: uint8
dimension: 3
sizes: 2 2 2
spacings: 1 1 1
encoding: raw'
EIGHT='\001\002\003\004\005\006\007\010'

# nrrd FILE FIELDS DATA_PRINTF: an attached NRRD: magic, fields, blank line, then DATA.
nrrd() { { printf 'NRRD0004\n%s\n\n' "$2"; printf "$3"; } > "$1"; }
# fields_with FROM TO: the valid fields with the line FROM replaced by TO.
fields_with() { printf '%s\n' "$FIELDS" | sed "s/^$1\$/$2/"; }

CASES="missing folder empty binary_junk wrong_magic missing_field bad_sizes zero_size two_sizes
dimension_4 huge_sizes overflow_sizes short_data long_data unsupported_type unsupported_encoding
nan_spacing negative_spacing rotated_axes duplicate_field nul_in_header header_never_ends
long_header_line corrupt_gzip truncated_gzip gzip_short missing_data_file data_file_folder
detached_short_data raw_bad_name raw_wrong_length raw_single_voxel single_voxel flat_axis
tiny_spacing huge_spacing all_nan bad_limit_variable
width_too_large height_zero threads_zero negative_step nan_step nan_azimuth unknown_option bad_spec out_bad_type
out_missing_folder"
# Also, for the chapters that march (02 on; tests/hardening/CMakeLists.txt runs them there):
# step_too_fine and step_beyond_float (chapter 01 takes no steps), and each chapter's own numbers,
# nan_ert, nan_iso, nan_start_offset and infinite_window.
[ "$CASE" = list ] && { echo $CASES; exit 0; }

fresh_dir "$WORK"
VOLUME="$WORK/volume.nrrd"   # the file at fault; NAME is what the error must mention
OUT="$WORK/out.png"
set --                      # extra chapter options
NAME=$VOLUME
case $CASE in
  missing)              VOLUME="$WORK/no_such_file.nrrd"; NAME=$VOLUME ;;
  folder)               VOLUME="$WORK/a_folder.nrrd"; NAME=$VOLUME; mkdir "$VOLUME" ;;
  empty)                : > "$VOLUME" ;;
  binary_junk)          printf '\377\376\r\033[2J\000\001\n\002' > "$VOLUME" ;;
  wrong_magic)          { printf 'P6\n'; printf '%s\n\n' "$FIELDS"; printf "$EIGHT"; } > "$VOLUME" ;;
  missing_field)        nrrd "$VOLUME" "$(fields_with 'sizes: 2 2 2' '')" "$EIGHT" ;;
  bad_sizes)            nrrd "$VOLUME" "$(fields_with 'sizes: 2 2 2' 'sizes: 2 -2 2')" "$EIGHT" ;;
  zero_size)            nrrd "$VOLUME" "$(fields_with 'sizes: 2 2 2' 'sizes: 2 0 2')" "$EIGHT" ;;
  two_sizes)            nrrd "$VOLUME" "$(fields_with 'sizes: 2 2 2' 'sizes: 2 4')" "$EIGHT" ;;
  dimension_4)          nrrd "$VOLUME" "$(fields_with 'dimension: 3' 'dimension: 4')" "$EIGHT" ;;
  huge_sizes)           nrrd "$VOLUME" "$(fields_with 'sizes: 2 2 2' 'sizes: 100000 100000 100000')" "$EIGHT" ;;
  overflow_sizes)       nrrd "$VOLUME" "$(fields_with 'sizes: 2 2 2' 'sizes: 2147483647 2147483647 2147483647')" "$EIGHT" ;;
  short_data)           nrrd "$VOLUME" "$FIELDS" '\001\002\003' ;;
  long_data)            nrrd "$VOLUME" "$FIELDS" "$EIGHT$EIGHT" ;;
  unsupported_type)     nrrd "$VOLUME" "$(fields_with 'type: uint8' 'type: double')" "$EIGHT$EIGHT$EIGHT$EIGHT$EIGHT$EIGHT$EIGHT$EIGHT" ;;
  unsupported_encoding) nrrd "$VOLUME" "$(fields_with 'encoding: raw' 'encoding: bzip2')" "$EIGHT" ;;
  nan_spacing)          nrrd "$VOLUME" "$(fields_with 'spacings: 1 1 1' 'spacings: 1 nan 1')" "$EIGHT" ;;
  negative_spacing)     nrrd "$VOLUME" "$(fields_with 'spacings: 1 1 1' 'spacings: 1 1 -1.5')" "$EIGHT" ;;
  rotated_axes)         nrrd "$VOLUME" "$(fields_with 'spacings: 1 1 1' 'space directions: (0,1,0) (1,0,0) (0,0,1)')" "$EIGHT" ;;
  duplicate_field)      nrrd "$VOLUME" "$FIELDS
sizes: 2 2 2" "$EIGHT" ;;
  nul_in_header)        { printf 'NRRD0004\ntype: ui\000nt8\n'; printf '%s\n\n' "$FIELDS"; } > "$VOLUME" ;;
  header_never_ends)    printf 'NRRD0004\n%s\n' "$FIELDS" > "$VOLUME" ;;
  long_header_line)     { printf 'NRRD0004\n# '; head -c 70000 /dev/zero | tr '\000' x; printf '\n%s\n\n' "$FIELDS"; printf "$EIGHT"; } > "$VOLUME" ;;
  corrupt_gzip)         nrrd "$VOLUME" "$(fields_with 'encoding: raw' 'encoding: gzip')" '\037\213\010\000\000\000\000\000\000\003garbage!' ;;
  truncated_gzip)       { printf 'NRRD0004\n%s\n\n' "$(fields_with 'encoding: raw' 'encoding: gzip')"
                          printf "$EIGHT" | gzip -c | head -c 12; } > "$VOLUME" ;;
  gzip_short)           { printf 'NRRD0004\n%s\n\n' "$(fields_with 'encoding: raw' 'encoding: gzip')"
                          printf '\001\002\003' | gzip -c; } > "$VOLUME" ;;
  missing_data_file)    VOLUME="$WORK/volume.nhdr"; NAME=$VOLUME
                        printf 'NRRD0004\n%s\ndata file: volume.raw\n\n' "$FIELDS" > "$VOLUME" ;;
  data_file_folder)     VOLUME="$WORK/volume.nhdr"; NAME=$VOLUME; mkdir "$WORK/data"
                        printf 'NRRD0004\n%s\ndata file: data\n\n' "$FIELDS" > "$VOLUME" ;;
  detached_short_data)  VOLUME="$WORK/volume.nhdr"; NAME="$WORK/volume.raw"
                        printf 'NRRD0004\n%s\ndata file: volume.raw\n\n' "$FIELDS" > "$VOLUME"
                        printf '\001\002' > "$WORK/volume.raw" ;;
  raw_bad_name)         VOLUME="$WORK/volume.raw"; NAME=$VOLUME; printf "$EIGHT" > "$VOLUME" ;;
  raw_wrong_length)     VOLUME="$WORK/v_2x2x2_uint8.raw"; NAME=$VOLUME; printf "$EIGHT\001" > "$VOLUME" ;;
  raw_single_voxel)     VOLUME="$WORK/v_1x1x1_uint8.raw"; NAME=$VOLUME; printf '\001' > "$VOLUME" ;;
  single_voxel)         nrrd "$VOLUME" "$(fields_with 'sizes: 2 2 2' 'sizes: 1 1 1')" '\001' ;;
  flat_axis)            nrrd "$VOLUME" "$(fields_with 'sizes: 2 2 2' 'sizes: 2 2 1')" '\001\002\003\004' ;;
  tiny_spacing)         nrrd "$VOLUME" "$(fields_with 'spacings: 1 1 1' 'spacings: 1e-300 1e-300 1e-300')" "$EIGHT" ;;
  huge_spacing)         nrrd "$VOLUME" "$(fields_with 'spacings: 1 1 1' 'spacings: 1 1e300 1')" "$EIGHT" ;;
  all_nan)              nrrd "$VOLUME" "$(fields_with 'type: uint8' 'type: float')" \
                          "$(printf '%s' '\000\000\300\177' | sed 's/.*/&&&&&&&&/')" ;;
  bad_limit_variable)   nrrd "$VOLUME" "$FIELDS" "$EIGHT"; NAME=VR_MAX_VOLUME_BYTES
                        VR_MAX_VOLUME_BYTES=lots; export VR_MAX_VOLUME_BYTES ;;
  width_too_large)      VOLUME=sphere:8; NAME=--width; set -- --width 100000 ;;
  height_zero)          VOLUME=sphere:8; NAME=--height; set -- --height 0 ;;
  threads_zero)         VOLUME=sphere:8; NAME=--threads; set -- --threads 0 ;;
  negative_step)        VOLUME=sphere:8; NAME=--step; set -- --step -1 ;;
  nan_step)             VOLUME=sphere:8; NAME=--step; set -- --step nan ;;
  step_too_fine)        VOLUME=sphere:8; NAME=--step; set -- --step 1e-9 ;;     # 3e11 samples a ray: int wrapped
  step_beyond_float)    VOLUME=sphere:8; NAME=--step; set -- --step 1e300 ;;    # inf as float: no sample
  nan_azimuth)          VOLUME=sphere:8; NAME=--azimuth; set -- --azimuth nan ;;  # crashed ch02-05 (SIGSEGV)
  nan_ert)              VOLUME=sphere:8; NAME=--ert; set -- --ert nan ;;          # ran, a threshold no comparison meets
  nan_iso)              VOLUME=sphere:8; NAME=--iso; set -- --ray first-hit --iso nan ;;   # ran, no sample can reach it
  nan_start_offset)     VOLUME=sphere:8; NAME=--start-offset; set -- --jitter off --start-offset nan ;;   # SIGSEGV
  infinite_window)      VOLUME=sphere:8; NAME=--window; set -- --ray max --window 0,inf ;;   # all black
  unknown_option)       VOLUME=sphere:8; NAME=--colour-me-surprised; set -- --colour-me-surprised ;;
  bad_spec)             VOLUME=sphere:many; NAME=sphere:many ;;
  out_bad_type)         VOLUME=sphere:8; OUT="$WORK/out.bmp"; NAME=$OUT ;;
  out_missing_folder)   VOLUME=sphere:8; OUT="$WORK/no/such/folder/out.png"; NAME=$OUT ;;
  *)                    fail "unknown case '$CASE' (sh $0 - - list)" ;;
esac

"$CHAPTER" --volume "$VOLUME" --out "$OUT" --width 16 --height 16 "$@" \
  > "$WORK/stdout.txt" 2> "$WORK/stderr.txt"
rc=$?
echo "$CASE: exit $rc: $(cat "$WORK/stderr.txt")"
expect_one_line_error "$rc" "$WORK/stderr.txt" "$NAME"
[ ! -s "$WORK/stdout.txt" ] || fail "stdout is not empty: $(cat "$WORK/stdout.txt")"
expect_no_images "$WORK"
[ ! -e "$OUT" ] || fail "$OUT was written"
