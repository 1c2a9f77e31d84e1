#!/usr/bin/env bash
# caligo send against caligo projectord over loopback TCP: every frame acknowledged and drawn.
#   projector_session.sh CALIGO WORKDIR
set -u
caligo=$1; work=$2
mkdir -p "$work"
rm -f "$work/port"
"$caligo" projectord --listen 127.0.0.1:0 --once --port-file "$work/port" --log "$work/projectord.log" --json > "$work/projectord.json" 2>&1 &
daemon=$!
for _ in $(seq 100); do [ -s "$work/port" ] && break; sleep 0.05; done
if [ ! -s "$work/port" ]; then echo "projectord did not start"; kill $daemon 2>/dev/null; exit 1; fi
out=$("$caligo" send --projector "tcp://127.0.0.1:$(cat "$work/port")" --frames 40 --eye-distance 1km --json)
code=$?
wait $daemon
printf '%s\n' "$out"
cat "$work/projectord.json"
[ $code -eq 0 ] || { echo "send exited $code"; exit 1; }
for want in '"frames_sent": 40' '"frames_acked": 40' '"lost": 0'; do
  [[ "$out" == *"$want"* ]] || { echo "missing $want"; exit 1; }
done
# Every list is drawn or reported lost by the projector (superseded when a starved host or
# projector let two commits meet in one field) — and nearly all are drawn.
# The projector's log names the list drawn in every field: count them there.
drawn=$(grep -o '^field [0-9]* list [1-9][0-9]*' "$work/projectord.log" | awk '{print $4}' | sort -u | wc -l)
lost_there=$(grep -o '"lists_lost": [0-9]*' "$work/projectord.json" | grep -o '[0-9]*$')
[ $((drawn + lost_there)) -eq 40 ] || { echo "drawn $drawn + lost $lost_there != 40"; exit 1; }
[ "$drawn" -ge 30 ] || { echo "only $drawn of 40 drawn"; exit 1; }
seen=$([[ "$out" =~ \"frames_executed\":\ ([0-9]+) ]] && echo "${BASH_REMATCH[1]}")
# The host's own count samples the projector's STATUS replies: a loaded machine misses some.
[ "$seen" -ge 20 ] || { echo "the host saw only $seen lists drawn"; exit 1; }
grep -q '^frame commit seq' "$work/projectord.log" || { echo "no commits in the log"; exit 1; }
echo ok
