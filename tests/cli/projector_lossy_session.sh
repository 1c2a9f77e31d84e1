#!/usr/bin/env bash
# caligo send over a lossy link: projectord drops every 7th frame it receives (chunks, commits,
# status requests alike). The host sends refused or unanswered lists again; every list is
# acknowledged or counted lost, and retransmission brings nearly all through.
#   projector_lossy_session.sh CALIGO WORKDIR
set -u
caligo=$1; work=$2
mkdir -p "$work"
. "$(dirname "${BASH_SOURCE[0]}")/session_lib.sh"
start_daemon "$work/port" "$work/projectord.json" \
  "$caligo" projectord --listen 127.0.0.1:0 --once --port-file "$work/port" --drop-every 7 --log "$work/projectord.log" --json
out=$("$caligo" send --projector "tcp://127.0.0.1:$(cat "$work/port")" --frames 40 --eye-distance 1km --json)
code=$?
wait $daemon
printf '%s\n' "$out"
cat "$work/projectord.json"
[ $code -eq 0 ] || { echo "send exited $code"; exit 1; }
num() { [[ "$out" =~ \"$1\":\ ([0-9]+) ]] && echo "${BASH_REMATCH[1]}"; }
acked=$(num lists_acked); lost=$(num lists_lost); retransmits=$(num retransmits)
# The host's "drawn" against the projector's own log of the lists it drew: the host never counts a
# list drawn that the projector did not draw, and every list it did not see drawn is reported lost.
executed=$(num lists_drawn)
drawn=$(grep -o '^field [0-9]* list [1-9][0-9]*' "$work/projectord.log" | awk '{print $4}' | sort -u | wc -l)
[ "$executed" -le "$drawn" ] || { echo "host saw $executed drawn, the projector drew $drawn"; exit 1; }
# Every list the projector never drew is among those the host reports lost (none lost silently).
[ $((40 - drawn)) -le "$lost" ] || { echo "the projector drew $drawn of 40, the host reports only $lost lost"; exit 1; }
[ "$acked" -ge "$executed" ] || { echo "drawn lists that were never acknowledged"; exit 1; }
[ "$retransmits" -ge 1 ] || { echo "no retransmits over a lossy link"; exit 1; }
[ "$lost" -le 4 ] || { echo "$lost of 40 lists lost despite retransmission"; exit 1; }
grep -q '"frames_dropped": [1-9]' "$work/projectord.json" || { echo "the link dropped nothing"; exit 1; }
echo ok
