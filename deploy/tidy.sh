#!/usr/bin/env bash
# Runs clang-tidy (the checks of .clang-tidy) over the project's own .cc files, in parallel.
# Usage: deploy/tidy.sh [--build DIR] [FILE...]
# Without FILEs: every tracked .cc file that DIR (default build/) compiles, so no generated code.
# DIR must be built (the generated protobuf and IDL headers are needed). Prints one summary line;
# exits non-zero on any finding. Installs nothing: clang-tidy comes with deploy/setup.sh.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$here/build
if [ "${1:-}" = "--build" ]; then build=$(cd "$2" && pwd); shift 2; fi
db=$build/compile_commands.json
if [ ! -f "$db" ]; then
  echo "tidy: $db not found; configure and build first (deploy/setup.sh)" >&2
  exit 2
fi

if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(cd "$here" && git ls-files '*.cc' | while read -r f; do
    if grep -qF "\"file\": \"$here/$f\"" "$db"; then echo "$here/$f"; fi
  done)
fi
if [ ${#files[@]} -eq 0 ]; then
  echo "tidy: no files to check" >&2
  exit 2
fi

logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
start=$(date +%s)
# one clang-tidy per file on every core; each writes its own log, and a failure leaves a marker.
# -Wno-error: compiler warnings are the -Werror GCC build's job, only the checks count here
export build logs
printf '%s\n' "${files[@]}" | xargs -P "$(nproc)" -I{} sh -c '
  log="$logs/$(echo "$1" | tr / _).log"
  clang-tidy -p "$build" --quiet --extra-arg=-Wno-error "$1" >"$log" 2>&1 || touch "$log.failed"' _ {}

# a header's finding shows up once per file that includes it: count each location once
findings=$(cat "$logs"/*.log | grep -E '^[^ ]+:[0-9]+:[0-9]+: (warning|error): ' | sort -u || true)
failed=$(find "$logs" -name '*.failed' | wc -l)
count=$(printf '%s' "$findings" | grep -c . || true)
if [ "$count" -gt 0 ]; then
  printf '%s\n' "$findings"
elif [ "$failed" -gt 0 ]; then
  # clang-tidy failed without a finding in the usual form (e.g. a missing header): show why
  for f in "$logs"/*.failed; do cat "${f%.failed}"; done
fi
checks=$(printf '%s' "$findings" | grep -oE '\[[a-z0-9.,-]+\]$' |
  sed 's/,-warnings-as-errors//; s/[][]//g' | sort | uniq -c | sort -rn |
  awk '{printf "%s%s %s", sep, $2, $1; sep=", "}' || true)
echo "tidy: ${#files[@]} files, $count findings${checks:+ ($checks)}, $failed files not clean," \
  "$(($(date +%s) - start)) s"
[ "$count" -eq 0 ] && [ "$failed" -eq 0 ]
