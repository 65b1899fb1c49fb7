#!/usr/bin/env bash
# The test command: builds (incrementally) and runs every ctest suite.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
# (The build's log in the build directory: a fixed path was shared by the test runs of all clones.)
mkdir -p "$build"
"$root/scripts/build.sh" >"$build/build.log" 2>&1 || { tail -50 "$build/build.log"; echo "test.sh: the build failed (log: $build/build.log)" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
ctest --test-dir "$build" --output-on-failure -j2 "$@"
