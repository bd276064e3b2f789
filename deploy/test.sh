#!/usr/bin/env bash
# Sets everything up (Debian packages, build into build/) and runs every test with CTest.
# Extra arguments go to ctest, e.g. deploy/test.sh -L unit
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
setup_args=()
[ "${CI:-}" = "true" ] && setup_args+=(--werror)
"$here/deploy/setup.sh" "${setup_args[@]}"
ctest --test-dir "$here/build" --output-on-failure -j 2 "$@"
