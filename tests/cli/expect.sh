#!/usr/bin/env bash
# Runs a command and checks its exit code and, optionally, that its output (stdout and stderr)
# matches a POSIX extended regex.
#   expect.sh CODE REGEX -- command args...     (REGEX "" checks nothing)
set -u
want_code=$1; want_regex=$2; shift 3
out=$("$@" 2>&1); code=$?
printf '%s\n' "$out"
if [ "$code" -ne "$want_code" ]; then
  echo "expect.sh: exit code $code, wanted $want_code" >&2; exit 1
fi
# Bash's =~ is POSIX ERE over the whole output, so a pattern may span lines ('\n' in CMake is a
# real newline here).
if [ -n "$want_regex" ] && ! [[ "$out" =~ $want_regex ]]; then
  echo "expect.sh: output does not match /$want_regex/" >&2; exit 1
fi
exit 0
