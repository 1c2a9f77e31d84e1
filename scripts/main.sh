#!/usr/bin/env bash
# The main job: install what is needed, build caligo (Release) and run `caligo demo`: the default
# airport on the default hybrid display at CAT I, II and IIIa RVR, by night and by day, verified on
# the emulated display (images, ILDA fields and the report go to ./caligo-demo).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/install-deps.sh main
cmake --preset release
cmake --build --preset release --target caligo
./build/release/apps/caligo demo "$@"
