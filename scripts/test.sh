#!/usr/bin/env bash
# The test command: builds (incrementally) and runs every ctest suite.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
"$root/scripts/build.sh" >"${TMPDIR:-/tmp}/sinter-build.log" 2>&1 || { tail -50 "${TMPDIR:-/tmp}/sinter-build.log"; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
ctest --test-dir "$build" --output-on-failure -j2 "$@"
