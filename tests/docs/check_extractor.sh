#!/usr/bin/env bash
# The extractor on tests/docs/fixture.md writes the functions and hoisted includes it should, and
# refuses the fences it must (an error, not a snippet silently left out).
# Usage: check_extractor.sh <extract_snippets> <fixture.md> <scratch folder>
set -u
extractor=$1 fixture=$2 scratch=$3
mkdir -p "$scratch"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

out=$scratch/fixture.cpp
"$extractor" "$fixture" tests/fixture.md "$out" || fail "the extractor refused the fixture"
expect() { grep -qF -- "$1" "$out" || fail "generated file lacks: $1"; }
refuse() { grep -qF -- "$1" "$out" && fail "generated file holds: $1"; }
expect 'void snippet_tests_fixture_md_1() {'
expect 'void snippet_tests_fixture_md_2() {'
expect '"tests/fixture.md:9", &snippet_tests_fixture_md_1, false'
expect '"tests/fixture.md:23", &snippet_tests_fixture_md_2, true'
expect 'const std::vector<int> values{1, 2};'
expect '"yaml_tests_fixture_md_1", "tests/fixture.md:38", "scene"'
expect 'format: parvis-sim-scene'
refuse 'snippet_tests_fixture_md_3'
refuse 'not_a_statement'
refuse 'opencl_c_is_not_extracted'
refuse 'not extracted'
refuse 'version: 1'
# Each include once, above every function.
[ "$(grep -c '^#include <cstdio>$' "$out")" = 1 ] || fail "#include <cstdio> is not hoisted exactly once"
first_function=$(grep -n '^namespace snippet_' "$out" | head -1 | cut -d: -f1)
last_include=$(grep -n '^#include <' "$out" | tail -1 | cut -d: -f1)
[ -n "$first_function" ] && [ -n "$last_include" ] && [ "$last_include" -lt "$first_function" ] ||
  fail "the includes are not hoisted above the functions"
# The body keeps the markdown's line numbers for the compiler's messages.
expect "#line 10 \"$fixture\""

refused() {  # <what> <markdown>: the extractor must exit non-zero and write nothing
  printf '%s\n' "$2" > "$scratch/bad.md"
  rm -f "$scratch/bad.cpp"
  if "$extractor" "$scratch/bad.md" bad.md "$scratch/bad.cpp" 2> "$scratch/bad.err"; then
    fail "accepted $1"
  elif [ -e "$scratch/bad.cpp" ]; then
    fail "wrote a file for $1"
  fi
}
refused "an unclosed fence" $'```cpp\nint x = 0;'
refused "an unknown word after cpp" $'```cpp runs\n```'
refused "skip-compile without a reason" $'```cpp skip-compile\n```'
refused "C++ fenced as c++" $'```c++\n```'
refused "a yaml block without a loader" $'```yaml\na: 1\n```'
refused "an unknown yaml loader" $'```yaml pipeline\na: 1\n```'
refused "a fragment without a reason" $'```yaml fragment\na: 1\n```'

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed; generated file: $out"
  exit 1
fi
echo "extractor: all checks passed"
