#!/usr/bin/env bash
# expect_error.sh WORKDIR REGEX COMMAND...
# Passes when COMMAND exits non-zero and its output matches the extended regular expression REGEX.
set -uo pipefail
work=$1 pattern=$2
shift 2
mkdir -p "$work" && cd "$work" || exit 2
output=$(stdbuf -oL "$@" 2>&1)
status=$?
if ((status == 0)); then
  echo "expected a failure, but the command succeeded:"; echo "$output" | tail -5; exit 1
fi
if ! grep -Eq -- "$pattern" <<<"$output"; then
  echo "exit status $status, but the output does not match '$pattern':"; echo "$output" | tail -5; exit 1
fi
echo "refused as expected (status $status): $(grep -E -m1 -- "$pattern" <<<"$output")"
