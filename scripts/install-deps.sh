#!/usr/bin/env bash
# Installs the Debian packages in scripts/debian-packages.txt: all of them, or with `main` only
# those above its "tests only" line (what building and running the main job needs). Safe to run
# any number of times: apt-get skips what is already there. Needs root (or sudo) on Debian 12.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
list="$here/debian-packages.txt"
if [ "${1:-}" = main ]; then
  mapfile -t packages < <(sed '/^# --- tests only/,$d' "$list" | grep -Ev '^\s*(#|$)')
else
  mapfile -t packages < <(grep -Ev '^\s*(#|$)' "$list")
fi
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm, for the tests: Debian's package, unless an npm is already on the PATH (NodeSource's
# nodejs ships its own, and Debian's npm cannot be installed beside it).
if [ "${1:-}" != main ] && ! command -v npm > /dev/null; then
  dpkg-query -W -f='${Status}' npm 2>/dev/null | grep -q "install ok installed" || missing+=(npm)
fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
