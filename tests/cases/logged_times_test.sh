#!/usr/bin/env bash
# scripts/logged_times.sh: the logged times replace sinter-post's step x dt, a frame without a logged time
# is left empty and said so, and swapped or wrong arguments are refused with the files unchanged.
#   logged_times_test.sh SCRIPT WORK_DIR
set -uo pipefail
script=$1 work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 2
fail() { echo "FAIL: $*"; exit 1; }
printf 'step,time,densification,coordination\n0,0,0,6\n10,2.5,0.01,6.1\n20,7.5,0.02,6.2\n' > log.csv
header=step,time,n,densification,variance,theta_mean_deg,coordination_mean
printf '%s\n0,0,3,0,0.1,,6\n10,10,3,0.01,0.1,1,6.1\n20,20,3,0.02,0.1,2,6.2\n25,25,3,0.03,0.1,3,6.3\n' "$header" > post.csv
cp log.csv log.orig && cp post.csv post.orig
"$script" post.csv log.csv 2> swapped.txt && fail "swapped arguments accepted"
grep -qF "log.csv: not a sinter-post CSV" swapped.txt || fail "swapped: $(cat swapped.txt)"
cmp -s log.csv log.orig && cmp -s post.csv post.orig || fail "a refused call changed a file"
"$script" log.csv 2> /dev/null && fail "one argument accepted"
"$script" log.csv post.csv 2> missing.txt || fail "exit status $?: $(cat missing.txt)"
[[ $(cut -d, -f1,2 post.csv | tr '\n' ' ') == "step,time 0,0 10,2.5 20,7.5 25, " ]] || fail "times: $(cut -d, -f1,2 post.csv | tr '\n' ' ')"
grep -qF "post.csv: 1 frames have no logged time (left empty)" missing.txt || fail "no message for the frame without a time: $(cat missing.txt)"
[[ ! -e post.csv.tmp ]] || fail "left post.csv.tmp"
echo PASS
