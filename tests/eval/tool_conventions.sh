#!/usr/bin/env bash
# Every command-line tool keeps the same conventions (examples/cli/command_line.hpp): --help prints
# the usage on stdout and exits 0; an unknown option is named on stderr and exits 2.
# Usage: tool_conventions.sh <tool>...
set -u
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
failures=0
for tool in "$@"; do
  name="$(basename "$tool")"
  "$tool" --help > "$out/stdout" 2> "$out/stderr"
  rc=$?
  if [ "$rc" -ne 0 ] || ! grep -q "usage" "$out/stdout" || [ -s "$out/stderr" ]; then
    echo "FAIL: $name --help: exit code $rc, stdout $(head -c 80 "$out/stdout"), stderr $(head -c 200 "$out/stderr")"
    failures=$((failures + 1))
  fi
  "$tool" --no-such-option 1 > "$out/stdout" 2> "$out/stderr"
  rc=$?
  if [ "$rc" -ne 2 ] || ! grep -q -- "--no-such-option" "$out/stderr"; then
    echo "FAIL: $name --no-such-option: exit code $rc, stderr $(head -c 200 "$out/stderr")"
    failures=$((failures + 1))
  fi
done
[ "$failures" -eq 0 ] && echo "tool_conventions: $# tools keep them"
exit "$failures"
