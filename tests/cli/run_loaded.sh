#!/usr/bin/env bash
# caligo run on a loaded machine (a busy loop on every core), against one projectord over TCP,
# stopped by SIGINT: no field is lost silently — every list the run counts drawn is one the
# projector's own log shows drawn, so every list it never drew is among those reported lost —
# and the interrupt blanks the beam (PARAM_SET in the projector's log) and ends the run cleanly,
# its summary printed.
set -u
caligo=$1; work=$2
mkdir -p "$work"
. "$(dirname "${BASH_SOURCE[0]}")/session_lib.sh"
start_daemon "$work/p1" "$work/d1.json" "$caligo" projectord --listen 127.0.0.1:0 --once \
  --port-file "$work/p1" --log "$work/d1.log" --json
d1=$daemon
busy=()
for _ in $(seq "$(nproc)"); do (while :; do :; done) & busy+=($!); done
trap 'kill "${busy[@]}" 2>/dev/null' EXIT
"$caligo" run --rvr 350m --threshold icao --approach-from 1.2km --speed 120m/s --channels 1 \
  --frames 100000 --projector "tcp://127.0.0.1:$(cat "$work/p1")" --json \
  > "$work/run.json" 2> "$work/progress" &
run=$!
sleep 8
kill -INT $run
wait $run
code=$?
kill "${busy[@]}" 2>/dev/null
wait $d1
out=$(cat "$work/run.json")
printf '%s\n' "$out"
[ $code -eq 0 ] || { echo "run exited $code after SIGINT"; tail -5 "$work/progress"; exit 1; }
num() { [[ "$out" =~ \"$1\":\ ([0-9]+) ]] && echo "${BASH_REMATCH[1]}"; }
[[ "$out" =~ \"interrupted\":\ true ]] || { echo "the summary does not say interrupted"; exit 1; }
frames=$(num frames)
[ "$frames" -gt 100 ] && [ "$frames" -lt 100000 ] || { echo "$frames frames before SIGINT"; exit 1; }
[ "$(num lists_committed)" -eq "$frames" ] || { echo "committed $(num lists_committed) of $frames"; exit 1; }
drew=$(grep -o '^field [0-9]* list [1-9][0-9]*' "$work/d1.log" | awk '{print $4}' | sort -u | wc -l)
drawn=$(num lists_drawn); lost=$(num lists_lost)
[ "$drawn" -le "$drew" ] || { echo "the run counts $drawn drawn, the projector drew $drew"; exit 1; }
[ "$lost" -ge $((frames - drew)) ] || { echo "lost $lost < $frames - $drew never drawn: a silent loss"; exit 1; }
grep -q '^frame param_set' "$work/d1.log" || { echo "no blank (PARAM_SET) after SIGINT"; exit 1; }
echo "loaded: $frames frames, $drawn drawn (projector: $drew lists), $lost lost"
echo ok
