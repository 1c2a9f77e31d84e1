#!/usr/bin/env bash
# Installs what is needed, builds and runs every test:
#   1. Release build: unit, command-line and fuzz-corpus replay tests (CTest);
#   2. the same suite under AddressSanitizer + UndefinedBehaviorSanitizer;
#   3. the libFuzzer targets (clang), a bounded run over their corpora.
# `scripts/test.sh release|asan|fuzz` runs one pass only.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/install-deps.sh
# npm packages the tests drive caligo with (a third-party Ether Dream client), into the build
# tree; pinned versions.
if [ ! -d build/npm/node_modules/@laser-dac/ether-dream ]; then
  npm install --prefix build/npm --no-audit --no-fund --silent \
    @laser-dac/ether-dream@0.4.2 @laser-dac/core@0.4.2
fi
passes=("$@")
[ ${#passes[@]} -gt 0 ] || passes=(release asan fuzz)
jobs=$(nproc)
for pass in "${passes[@]}"; do
  case "$pass" in
    release|asan|fuzz) ;;
    *) echo "test.sh: unknown pass '$pass' (release, asan, fuzz)" >&2; exit 2 ;;
  esac
  echo "=== test pass: $pass ==="
  cmake --preset "$pass"
  if [ "$pass" = fuzz ]; then
    # Only the libFuzzer targets run in this pass: only they are built.
    cmake --build --preset "$pass" -j "$jobs" --target caligo_fuzzers
    ctest --preset "$pass" -R '^fuzz\.' -j "$jobs" --output-on-failure
  else
    cmake --build --preset "$pass" -j "$jobs"
    ctest --preset "$pass" -j "$jobs" --output-on-failure
  fi
done
