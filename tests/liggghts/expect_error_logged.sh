#!/usr/bin/env bash
# expect_error_logged.sh WORKDIR REGEX COMMAND...
# Like expect_error.sh, but runs COMMAND as a batch job would: standard output redirected to a file (fully
# buffered: no stdbuf) and a log file (-log WORKDIR/log.txt appended). Passes when COMMAND exits non-zero and
# both the output file and the log file hold REGEX: a message of a run stopped on one rank must not be lost.
set -uo pipefail
work=$1 pattern=$2
shift 2
mkdir -p "$work" && cd "$work" || exit 2
rm -f output.txt log.txt
"$@" -log "$work/log.txt" >output.txt 2>&1
status=$?
if ((status == 0)); then
  echo "expected a failure, but the command succeeded:"; tail -5 output.txt; exit 1
fi
for file in output.txt log.txt; do
  if ! grep -Eq -- "$pattern" "$file"; then
    echo "exit status $status, but $file does not hold '$pattern':"; tail -5 "$file"; exit 1
  fi
done
echo "refused as expected (status $status), in the output and the log: $(grep -E -m1 -- "$pattern" log.txt)"
