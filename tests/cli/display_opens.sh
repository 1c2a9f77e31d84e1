#!/usr/bin/env bash
# Every command that takes --display reads the display file once (host/display_setup.hpp): each
# is run under strace, and the opens of the file are counted. Before the DisplaySetup, render,
# calligraphic, check, run and qtg opened it twice (profile, then projector), demo once a case.
#   display_opens.sh CALIGO DATA_DIR WORK_DIR
set -uo pipefail
caligo=$(realpath "$1") data=$(realpath "$2") work=$3
command -v strace > /dev/null || { echo "display_opens: strace is missing (scripts/debian-packages.txt)" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
display="$data/small_hybrid.toml"
failed=0
count() {
  local name=$1; shift
  strace -f -qq -e trace=open,openat -o trace.txt "$caligo" "$@" --display "$display" \
    > out.txt 2>&1
  local rc=$? opens
  opens=$(grep -c "small_hybrid\.toml" trace.txt)
  # A command that stopped on its arguments (exit 2) proves nothing about its reads.
  if [ "$rc" -gt 1 ]; then
    echo "display_opens: '$name' exited $rc:" >&2; cat out.txt >&2
    failed=1
  elif [ "$opens" -ne 1 ]; then
    echo "display_opens: '$name' opened the display file $opens times (exit $rc)" >&2
    failed=1
  else
    echo "display_opens: '$name' opened it once (exit $rc)"
  fi
}
count render render --out frame.png
count calligraphic calligraphic --ilda field.ild
count emulate emulate --exr composite.exr
count check check --rvr 1200ft
count run run --frames 2
count "qtg vgs" qtg vgs
count "qtg features" qtg features
count demo demo --out demo
count display-threshold display-threshold --background 8cd/m2
exit $failed
