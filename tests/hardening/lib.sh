# Helpers the hardening tests share (sourced by the tests/hardening/*.sh scripts).
# A test fails with `fail MESSAGE` (exit 1); a test that cannot run here skips with exit 77.

fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "SKIP: $*"; exit 77; }

# fresh_dir DIR: an empty work folder.
fresh_dir() { rm -rf "$1" && mkdir -p "$1" || fail "cannot make $1"; }

# line_count FILE: the number of lines (a last line without '\n' counts too).
line_count() { awk 'END { print NR }' "$1"; }

# expect_one_line_error RC STDERR_FILE NAME: a non-zero exit and exactly one line on stderr
# that contains NAME (the file or option at fault).
expect_one_line_error() {
  [ "$1" -ne 0 ] || fail "exit status 0, expected an error"
  [ "$(line_count "$2")" -eq 1 ] || fail "stderr has $(line_count "$2") lines, expected 1: $(cat "$2")"
  grep -qF -- "$3" "$2" || fail "the error does not name '$3': $(cat "$2")"
}

# expect_no_images DIR: no image and no temporary file in DIR (write_image's temporaries are
# NAME.tmp.PID.EXT beside the target).
expect_no_images() {
  leftovers=$(find "$1" -maxdepth 1 \( -name '*.png' -o -name '*.exr' -o -name '*.tmp*' \) | head -n 5)
  [ -z "$leftovers" ] || fail "files left in $1: $leftovers"
}

# sanitized BINARY: true if BINARY was built with AddressSanitizer (ulimit -v cannot apply then:
# ASan reserves terabytes of address space for its shadow memory).
sanitized() { grep -q __asan_init "$1" 2>/dev/null; }
