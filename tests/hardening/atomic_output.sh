#!/bin/sh
# Atomic output and Ctrl-C (docs/hardening.md, "Output"): write_image writes NAME.tmp.PID.EXT
# and renames it, and the SIGINT handler (common/interrupt.cpp) removes that temporary.
#   failed_run     a run that fails (bad --volume, bad option) leaves an existing out.png
#                  byte-identical and leaves no temporary file;
#   sigint_render  SIGINT during a long render (--frames) exits 130, leaves out.png untouched and
#                  no temporary file, and prints no JSON line;
#   sigint_write   SIGINT while the PNG is being written (the temporary is open) exits 130 with
#                  "interrupted: no image written", removes the temporary and writes no image.
#   sh atomic_output.sh CHAPTER_BINARY WORK_DIR CASE
set -u
. "$(dirname "$0")/lib.sh"
CHAPTER=$1 WORK=$2 CASE=$3
fresh_dir "$WORK"
OUT="$WORK/out.png"
temporaries() { find "$WORK" -maxdepth 1 -name '*.tmp*' | head -n 5; }

# An existing image, and a copy to compare it with.
"$CHAPTER" --volume sphere:16 --width 24 --height 16 --out "$OUT" > /dev/null || fail "cannot render the first image"
cp "$OUT" "$WORK/before.png"
expect_unchanged() {
  cmp -s "$OUT" "$WORK/before.png" || fail "$OUT changed or vanished"
  [ -z "$(temporaries)" ] || fail "temporary files left: $(temporaries)"
}

# interrupt_after SECONDS|PIPE ARGS...: starts the chapter with SIGINT at its default action (a
# background job of a script would inherit it ignored) and sends SIGINT after SECONDS; leaves the
# exit status in $rc.  PIPE: first makes the chapter's temporary image (OUT.tmp.PID.png; the PID
# is known once started, as env execs the chapter) a named pipe that a reader opens but never
# reads, so the writer fills the pipe and blocks inside write_image, mid-write, with the
# temporary registered: the interrupt lands mid-write every time, on any machine.
interrupt_after() {
  when=$1; shift
  env --default-signal=INT "$CHAPTER" "$@" > "$WORK/stdout.txt" 2> "$WORK/stderr.txt" &
  pid=$!
  reader=
  if [ "$when" = PIPE ]; then
    pipe="$OUT.tmp.$pid.png"
    mkfifo "$pipe" || fail "cannot make a named pipe"
    ( exec 3< "$pipe"; : > "$WORK/writer_opened"; exec sleep 300 ) &
    reader=$!
    tries=0
    until [ -e "$WORK/writer_opened" ]; do
      kill -0 "$pid" 2> /dev/null || { kill "$reader"; fail "the chapter ended before writing: $(cat "$WORK/stderr.txt")"; }
      tries=$((tries + 1)); [ "$tries" -lt 3000 ] || { kill -KILL "$pid" "$reader"; fail "no write after 60 s"; }
      sleep 0.02
    done
    rm "$WORK/writer_opened"
    sleep 0.5   # the writer fills the pipe's buffer and blocks
  else
    sleep "$when"
    kill -0 "$pid" 2> /dev/null || fail "the chapter ended before the signal: $(cat "$WORK/stderr.txt")"
  fi
  kill -INT "$pid"
  # A chapter that ignored SIGINT would run on: give it 30 s, then kill it and fail.
  tries=0
  while kill -0 "$pid" 2> /dev/null && [ "$tries" -lt 300 ]; do sleep 0.1; tries=$((tries + 1)); done
  if kill -0 "$pid" 2> /dev/null; then
    kill -KILL "$pid" $reader; fail "still running 30 s after SIGINT"
  fi
  wait "$pid"; rc=$?
  [ -z "$reader" ] || { kill "$reader"; wait "$reader"; } 2> /dev/null
  echo "$CASE: exit $rc: $(cat "$WORK/stderr.txt")"
}

case $CASE in
  failed_run)
    "$CHAPTER" --volume "$WORK/missing.nrrd" --out "$OUT" 2> "$WORK/stderr.txt"
    rc=$?
    expect_one_line_error "$rc" "$WORK/stderr.txt" "$WORK/missing.nrrd"
    expect_unchanged
    "$CHAPTER" --volume sphere:16 --width 0 --out "$OUT" 2> "$WORK/stderr.txt"
    expect_one_line_error "$?" "$WORK/stderr.txt" "--width"
    expect_unchanged
    ;;
  sigint_render)
    interrupt_after 0.5 --volume sphere:32 --width 2048 --height 2048 --frames 100000 --out "$OUT"
    [ "$rc" -eq 130 ] || fail "exit status $rc, expected 130 (128 + SIGINT)"
    [ ! -s "$WORK/stdout.txt" ] || fail "stdout is not empty: $(cat "$WORK/stdout.txt")"
    expect_unchanged
    ;;
  sigint_write)
    rm "$OUT"
    # 2048 x 2048: its PNG (about 150 KB) is larger than a pipe's buffer (64 KiB).
    interrupt_after PIPE --volume sphere:16 --width 2048 --height 2048 --azimuth 30 --elevation 20 --out "$OUT"
    [ "$rc" -eq 130 ] || fail "exit status $rc, expected 130 (128 + SIGINT)"
    grep -qF "interrupted: no image written" "$WORK/stderr.txt" || fail "no 'interrupted' message"
    [ ! -e "$OUT" ] || fail "$OUT was written"
    [ -z "$(temporaries)" ] || fail "temporary files left: $(temporaries)"
    ;;
  *) fail "unknown case '$CASE'" ;;
esac
exit 0
