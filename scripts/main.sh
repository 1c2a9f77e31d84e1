#!/usr/bin/env bash
# The main job: install what is needed, build caligo (Release) and run it.
# Until the display pipeline exists the main job is the RVR inverse table (`caligo rvr table`).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release --target caligo
./build/release/apps/caligo rvr table "$@"
