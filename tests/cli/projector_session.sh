#!/usr/bin/env bash
# caligo send against caligo projectord over loopback TCP: every frame acknowledged and drawn.
#   projector_session.sh CALIGO WORKDIR
set -u
caligo=$1; work=$2
mkdir -p "$work"
. "$(dirname "${BASH_SOURCE[0]}")/session_lib.sh"
start_daemon "$work/port" "$work/projectord.json" \
  "$caligo" projectord --listen 127.0.0.1:0 --once --port-file "$work/port" --log "$work/projectord.log" --json
out=$("$caligo" send --projector "tcp://127.0.0.1:$(cat "$work/port")" --frames 40 --eye-distance 1km --json)
code=$?
wait $daemon
printf '%s\n' "$out"
cat "$work/projectord.json"
[ $code -eq 0 ] || { echo "send exited $code"; exit 1; }
for want in '"lists_committed": 40' '"lists_acked": 40' '"lists_lost": 0'; do
  [[ "$out" == *"$want"* ]] || { echo "missing $want"; exit 1; }
done
# Every list is drawn or reported lost by the projector (superseded when a starved host or
# projector let two commits meet in one field) — and nearly all are drawn.
# The projector's log names the list drawn in every field: count them there.
drawn=$(drawn_or_lost "$work/projectord.log" "$work/projectord.json" 40) || { echo "$drawn"; exit 1; }
[ "$drawn" -ge 30 ] || { echo "only $drawn of 40 drawn"; exit 1; }
seen=$([[ "$out" =~ \"lists_drawn\":\ ([0-9]+) ]] && echo "${BASH_REMATCH[1]}")
# The host's own count samples the projector's STATUS replies: a loaded machine misses some.
[ "$seen" -ge 20 ] || { echo "the host saw only $seen lists drawn"; exit 1; }
grep -q '^frame commit seq' "$work/projectord.log" || { echo "no commits in the log"; exit 1; }
echo ok
