#!/usr/bin/env bash
# A third-party client drives the emulated Ether Dream (issue 20): npm's @laser-dac/ether-dream,
# installed by scripts/test.sh into the build tree, streams a known 100-point frame for a while at
# 30 000 points/s to `caligo projectord --etherdream` on loopback, then stops it. The DAC must
# have received exactly the client's points — the frame, in order, over and over, as the client
# encodes them (tests/cli/ether_dream_client.js writes them with the package's own functions) —
# at the rate asked, and have counted the emergency stop.
#   ether_dream_npm.sh CALIGO NPM_PREFIX OUT_DIR
set -euo pipefail
caligo=$1 npm_prefix=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -d "$npm_prefix/node_modules/@laser-dac/ether-dream" ] || ! command -v node > /dev/null; then
  echo "the npm client is not installed in $npm_prefix (scripts/test.sh installs it)"
  [ "${CI:-}" = true ] && exit 1
  exit 77
fi
rm -rf "$out" && mkdir -p "$out"
"$caligo" projectord --etherdream --listen 127.0.0.1:0 --port-file "$out/port" --once \
  --points-out "$out/received.txt" --json > "$out/summary.json" &
dac=$!
trap 'kill $dac 2> /dev/null || true' EXIT
for _ in $(seq 200); do [ -s "$out/port" ] && break; sleep 0.05; done
port=$(cat "$out/port")
ETHER_ADDRESS="127.0.0.1:$port" NODE_PATH="$npm_prefix/node_modules" \
  node "$here/ether_dream_client.js" "$out/expected.txt" 1.5 30000 > "$out/client.log" 2>&1
wait $dac
trap - EXIT
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
summary = json.load(open(f"{out}/summary.json"))
frame = open(f"{out}/expected.txt").read().split("\n")[:-1]
got = open(f"{out}/received.txt").read().split("\n")[:-1]
fails = []
if len(frame) != 100:
    fails.append(f"the client's frame has {len(frame)} points")
if len(got) != summary["points_received"]:
    fails.append(f"{len(got)} points written, {summary['points_received']} counted")
# 1.5 s at 30 000 points/s with a 1799-point buffer ahead: at least a second's worth.
if len(got) < 30000:
    fails.append(f"only {len(got)} points received")
wrong = [k for k, line in enumerate(got) if line != frame[k % 100]]
if wrong:
    k = wrong[0]
    fails.append(f"{len(wrong)} points differ from the client's, first #{k}: {got[k]!r}, "
                 f"meant {frame[k % 100]!r}")
if summary["point_rate_pps"] != 30000:
    fails.append(f"point rate {summary['point_rate_pps']}")
if summary["emergency_stops"] != 1:
    fails.append(f"emergency stops {summary['emergency_stops']}")
if summary["overflows"] != 0:
    fails.append(f"overflows {summary['overflows']}")
print(f"received {len(got)} points = {len(got) / 100:.2f} frames, every one the client's; "
      f"rate {summary['point_rate_pps']} pps; underruns {summary['underruns']}, naks "
      f"{summary['naks']}, emergency stops {summary['emergency_stops']}")
for f in fails:
    print("FAIL:", f)
sys.exit(1 if fails else 0)
PY
