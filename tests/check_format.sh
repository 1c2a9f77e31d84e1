#!/usr/bin/env bash
# Fails, listing the files, when any tracked C++ source differs from its clang-format rendering.
set -u
fmt=${CLANG_FORMAT:-clang-format}
files=$(git ls-files '*.cpp' '*.hpp' 2>/dev/null || find . -path ./build -prune -o \( -name '*.cpp' -o -name '*.hpp' \) -print)
bad=0
for f in $files; do
  if ! "$fmt" --dry-run --Werror "$f" >/dev/null 2>&1; then echo "not clang-formatted: $f"; bad=1; fi
done
exit $bad
