#!/usr/bin/env bash
# Builds the unit tests (CTest label `unit`) with AddressSanitizer and UndefinedBehaviorSanitizer
# into build-asan/ and runs them; any finding fails its test.
# Usage: deploy/sanitize.sh [BUILD_DIR]   (default build-asan/; extra ctest arguments after --)
# Installs nothing (deploy/setup.sh does).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$here/build-asan
if [ $# -gt 0 ] && [ "$1" != "--" ]; then build=$1; shift; fi
[ "${1:-}" = "--" ] && shift

start=$(date +%s)
# -fno-sanitize-recover: an undefined-behaviour finding fails the test instead of printing a line
# in a passing one. -O1 -g1 keeps the build short and the reports readable; asserts stay on.
# No -Werror here: GCC warns falsely under sanitizers, and build/ checks the warnings.
mkdir -p "$build"
cmake -S "$here" -B "$build" -DDCADA_SANITIZE=address,undefined -DDCADA_BUILD_BENCHMARKS=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_CXX_FLAGS="-fno-sanitize-recover=all" >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; exit 1; }

# build only the executables of the unit tests (a test's name is its target's name); the
# layout checks (tests/layout) are scripts over the node executables of build/, and the docs
# checks (tests/docs) python over the committed results: not code to run under the sanitizers
mapfile -t targets < <(ctest --test-dir "$build" -N -L unit -E '^(layout|docs)_' |
  sed -n 's/^ *Test *#[0-9]*: *//p')
if [ ${#targets[@]} -eq 0 ]; then
  echo "sanitize: no unit tests found in $build" >&2
  exit 2
fi
cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
built=$(date +%s)

export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build" -L unit -E '^(layout|docs)_' --output-on-failure -j "$(nproc)" "$@"
echo "sanitize: ${#targets[@]} unit tests clean under address,undefined" \
  "(build $((built - start)) s, tests $(($(date +%s) - built)) s)"
