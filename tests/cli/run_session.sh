#!/usr/bin/env bash
# caligo run: the default approach at CAT II by night, 3 channels, against three projectord
# daemons (TCP, TCP, USB through umockdev). Every field drawn on a quiet link (checked against each
# projector's own log), the log shows the eye descending to the runway, and on the runway the
# farthest edge light seen lies within one edge-light spacing (60 m) of the RVR.
set -u
caligo=$1; work=$2; frames=${3:-900}
. "$(dirname "${BASH_SOURCE[0]}")/session_lib.sh"
wrapper=$(command -v umockdev-wrapper || true)
[ -n "$wrapper" ] || skip_or_fail "umockdev-wrapper is not installed (package umockdev)"
mkdir -p "$work"
start_daemon "$work/p1" "$work/d1.json" "$caligo" projectord --listen 127.0.0.1:0 --once \
  --port-file "$work/p1" --log "$work/d1.log" --json
d1=$daemon
start_daemon "$work/p2" "$work/d2.json" "$caligo" projectord --listen 127.0.0.1:0 --once \
  --port-file "$work/p2" --log "$work/d2.log" --json
d2=$daemon
start_daemon "$work/device" "$work/d3.json" "$wrapper" "$caligo" projectord --usb-vid 1209 \
  --usb-pid 0001 --once --device-file "$work/device" --log "$work/d3.log" --json
d3=$daemon
# 350 m (CAT II) from 1.2 km at 120 m/s: touchdown after 11.7 s (705 frames at 60 Hz), then the
# roll-out.
out=$(UMOCKDEV_DIR=$(cat "$work/device") "$wrapper" "$caligo" run --rvr 350m --threshold icao \
  --approach-from 1.2km --speed 120m/s --frames "$frames" \
  --projector "tcp://127.0.0.1:$(cat "$work/p1")" --projector "tcp://127.0.0.1:$(cat "$work/p2")" \
  --projector usb://1209:0001 --log "$work/run.jsonl" --json 2>"$work/progress")
code=$?
wait $d1 $d2 $d3
printf '%s\n' "$out"
[ $code -eq 0 ] || { echo "run exited $code"; cat "$work/progress"; exit 1; }
num() { [[ "$out" =~ \"$1\":\ ([0-9]+) ]] && echo "${BASH_REMATCH[1]}"; }
want=$((3 * frames))
[ "$(num lists_committed)" -eq $want ] || { echo "committed $(num lists_committed) != $want"; exit 1; }
[ "$(num lists_drawn)" -eq $want ] || { echo "drawn $(num lists_drawn) of $want on a quiet link"; exit 1; }
[ "$(num lists_lost)" -eq 0 ] || { echo "lost $(num lists_lost)"; exit 1; }
for k in 1 2 3; do
  drawn=$(grep -o '^field [0-9]* list [1-9][0-9]*' "$work/d$k.log" | awk '{print $4}' | sort -u | wc -l)
  [ "$drawn" -eq "$frames" ] || { echo "projector $k drew $drawn distinct lists of $frames"; exit 1; }
  grep -q '"lists_lost": 0' "$work/d$k.json" || { echo "projector $k lost lists"; cat "$work/d$k.json"; exit 1; }
done
grep -q "frame $frames/$frames" "$work/progress" || { echo "no progress line"; exit 1; }
python3 - "$work/run.jsonl" "$frames" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
assert len(lines) == int(sys.argv[2]), f"{len(lines)} log lines"
ups = [l["eye"]["up_m"] for l in lines]
assert ups[0] > ups[len(ups) // 3] > ups[-1], f"the eye does not descend: {ups[0]}, {ups[-1]}"
ground = [l for l in lines if l["eye"]["pitch_deg"] == 0.0]
assert len(ground) > 60, "the eye never reached the runway"
rvr = ground[0]["rvr_m"]
far = [l["farthest_visible_m"]["edge"] for l in ground]
bad = [f for f in far if abs(f - rvr) > 60.0]
assert not bad, f"edge lights seen at {min(far):.0f}..{max(far):.0f} m, RVR {rvr} m"
for k in ("frame", "t_s", "rvr_m", "background_cd_m2", "lights_drawn", "shed", "field_time_used_s", "stage_s"):
    assert k in lines[0], k
print(f"on the runway: edge lights seen {min(far):.0f}..{max(far):.0f} m at RVR {rvr} m")
PY
[ $? -eq 0 ] || exit 1
echo ok
