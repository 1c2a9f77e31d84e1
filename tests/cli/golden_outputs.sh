#!/usr/bin/env bash
# The outputs a user keeps, held byte for byte to recorded hashes, so that a change which moves
# code (issue 39's redesign, or any later one) cannot change a result unnoticed: the demo's
# summary.json, report, PNG previews, OpenEXR composites and ILDA fields; `check --json` by night,
# by day and on an apt.dat airport; `render`'s PNG and EXR; `calligraphic`'s ILDA field; and
# `schedule`'s light dump. Timings (the demo's `seconds`, render's `stage_s`) are taken out of the
# JSON before it is hashed; nothing else is.
#
#   golden_outputs.sh CALIGO DATA_DIR WORK_DIR HASH_FILE [--record]
#
# --record writes HASH_FILE afresh (after a change that is meant to change an output: say which
# and why in the commit). Without it, every line of HASH_FILE must match, and every output must
# have its line.
set -euo pipefail
caligo=$(realpath "$1") data=$(realpath "$2") work=$3 hashes=$(realpath -m "$4") mode=${5:-check}
rm -rf "$work"
mkdir -p "$work"
cd "$work"

# JSON without its timing keys, re-serialised as it was printed (key order kept).
untimed() {
  python3 - "$1" "$2" <<'EOF'
import json, sys
path, keys = sys.argv[1], sys.argv[2].split(",")
with open(path) as f:
    doc = json.load(f)
for k in keys:
    doc.pop(k, None)
with open(path, "w") as f:
    json.dump(doc, f, indent=2)
EOF
}

"$caligo" demo --out demo > /dev/null 2>&1
untimed demo/summary.json seconds
"$caligo" check --rvr 700ft --json > check-night.json
"$caligo" check --rvr 1200ft --background 1000cd/m2 --json > check-day.json
"$caligo" check --scene "$data/apt/fixture_1000.dat:XKLA:16" --rvr 1200ft --json > check-apt.json
"$caligo" render --rvr 550m --eye-distance 300m --all-raster --out render.png --exr render.exr \
  --json > render.json
untimed render.json stage_s
"$caligo" calligraphic --rvr 1200ft --eye-distance 1km --ilda calligraphic.ild --json \
  > calligraphic.json
"$caligo" schedule --rvr 1800ft --eye-distance 1km --json --dump-lights schedule-lights.json \
  > schedule.json

find . -type f | LC_ALL=C sort | sed 's|^\./||' | xargs sha256sum > actual.sha256
sed -i '/  actual\.sha256$/d' actual.sha256
if [ "$mode" = --record ]; then
  cp actual.sha256 "$hashes"
  echo "golden_outputs: recorded $(wc -l < "$hashes") hashes in $hashes"
  exit 0
fi
if ! diff -u "$hashes" actual.sha256; then
  echo "golden_outputs: outputs differ from $hashes (lines with + are this build's);" \
    "the files are in $work" >&2
  exit 1
fi
echo "golden_outputs: all $(wc -l < "$hashes") outputs as recorded"
