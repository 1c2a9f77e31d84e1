#!/usr/bin/env bash
# caligo send against caligo projectord over USB: the projector is a USB device emulated with
# umockdev in the daemon's process; the host, in another process, finds it by its ids through
# libusb (UMOCKDEV_DIR names the daemon's testbed). Every commit is acknowledged, every list drawn
# or reported lost by the projector. Without umockdev: skipped (exit 77), or failed under CI=true.
#   projector_usb_session.sh CALIGO WORKDIR
set -u
caligo=$1; work=$2
. "$(dirname "${BASH_SOURCE[0]}")/session_lib.sh"
wrapper=$(command -v umockdev-wrapper || true)
[ -n "$wrapper" ] || skip_or_fail "umockdev-wrapper is not installed (package umockdev)"
mkdir -p "$work"
start_daemon "$work/device" "$work/projectord.json" \
  "$wrapper" "$caligo" projectord --usb-vid 1209 --usb-pid 0001 --once --device-file "$work/device" \
  --log "$work/projectord.log" --json
out=$(UMOCKDEV_DIR=$(cat "$work/device") "$wrapper" "$caligo" send --projector usb://1209:0001 \
  --frames 40 --eye-distance 1km --json)
code=$?
wait $daemon
printf '%s\n' "$out"
cat "$work/projectord.json"
[ $code -eq 0 ] || { echo "send exited $code"; exit 1; }
for want in '"lists_committed": 40' '"lists_acked": 40' '"lists_lost": 0'; do
  [[ "$out" == *"$want"* ]] || { echo "missing $want"; exit 1; }
done
drawn=$(drawn_or_lost "$work/projectord.log" "$work/projectord.json" 40) || { echo "$drawn"; exit 1; }
grep -q '"current_list": 40' "$work/projectord.json" || { echo "the last list is not the one drawn"; exit 1; }
echo ok
