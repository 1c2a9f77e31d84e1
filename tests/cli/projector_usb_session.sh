#!/usr/bin/env bash
# caligo send against caligo projectord over USB: the projector is a USB device emulated with
# umockdev in the daemon's process; the host, in another process, finds it by its ids through
# libusb (UMOCKDEV_DIR names the daemon's testbed). Every commit is acknowledged, every list drawn
# or reported lost by the projector. Exit 77 (skipped, with the reason) without umockdev.
#   projector_usb_session.sh CALIGO WORKDIR
set -u
caligo=$1; work=$2
wrapper=$(command -v umockdev-wrapper || true)
if [ -z "$wrapper" ]; then echo "SKIP: umockdev-wrapper is not installed (package umockdev)"; exit 77; fi
mkdir -p "$work" && rm -f "$work/device"
"$wrapper" "$caligo" projectord --usb-vid 1209 --usb-pid 0001 --once --device-file "$work/device" \
  --log "$work/projectord.log" --json > "$work/projectord.json" 2>&1 &
daemon=$!
for _ in $(seq 100); do [ -s "$work/device" ] && break; sleep 0.05; done
if [ ! -s "$work/device" ]; then echo "projectord did not start:"; cat "$work/projectord.json"; kill $daemon 2>/dev/null; exit 1; fi
out=$(UMOCKDEV_DIR=$(cat "$work/device") "$wrapper" "$caligo" send --projector usb://1209:0001 \
  --frames 40 --eye-distance 1km --json)
code=$?
wait $daemon
printf '%s\n' "$out"
cat "$work/projectord.json"
[ $code -eq 0 ] || { echo "send exited $code"; exit 1; }
for want in '"frames_sent": 40' '"frames_acked": 40' '"lost": 0'; do
  [[ "$out" == *"$want"* ]] || { echo "missing $want"; exit 1; }
done
drawn=$(grep -o '^field [0-9]* list [1-9][0-9]*' "$work/projectord.log" | awk '{print $4}' | sort -u | wc -l)
lost_there=$(grep -o '"lists_lost": [0-9]*' "$work/projectord.json" | grep -o '[0-9]*$')
[ $((drawn + lost_there)) -eq 40 ] || { echo "drawn $drawn + lost $lost_there != 40"; exit 1; }
grep -q '"current_list": 40' "$work/projectord.json" || { echo "the last list is not the one drawn"; exit 1; }
echo ok
