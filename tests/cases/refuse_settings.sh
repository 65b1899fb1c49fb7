#!/usr/bin/env bash
# The case files check their settings before anything runs: each bad setting below must stop the run
# (non-zero status) with its message, before the packing starts, and leave no stray directories; so must
# a stage sinter of a packing of one sphere or without contacts.
#   refuse_settings.sh LIGGGHTS CASES_DIR WORK_DIR
set -uo pipefail
liggghts=$1 cases=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 2
failures=0
# expect SYSTEM_FILE REGEX -var NAME VALUE ...
expect() {
  local input=$1 pattern=$2
  shift 2
  "$liggghts" -in "$cases/$input" -var cases "$cases" -log none "$@" -var out "$work/out" > run.txt 2>&1
  local status=$?
  if ((status == 0)) || ! grep -Eq -- "$pattern" run.txt || grep -q '^packing: natoms [0-9]* edge' run.txt; then
    echo "FAIL ($*): status $status, expected '$pattern' before the packing:"; tail -3 run.txt; failures=$((failures + 1))
  else
    echo "ok ($*): $(grep -E -m1 -- "$pattern" run.txt)"
  fi
}
s1=system1/in.system1
expect $s1 '^ERROR: natoms = 10.5 is not a whole number in \[1, 2147483647\]$' -var natoms 10.5
expect $s1 '^ERROR: natoms = 0 is not a whole number' -var natoms 0
expect $s1 '^ERROR: fraction = 1.5 is outside the accepted range \(0, 1\)' -var fraction 1.5
expect $s1 '^ERROR: spread = 0.1 needs distribution normal' -var spread 0.1
expect system2/in.system2 '^ERROR: spread = 0.5 is outside the accepted range \[0, 0.48\]' -var spread 0.5
expect $s1 '^ERROR: Label wasn.t found' -var packModel Sticky
expect $s1 '^ERROR: Label wasn.t found' -var integrator Implicit
expect $s1 '^ERROR: timestepping adaptive needs integrator quasistatic \(integrator = implicit\)' -var timestepping adaptive
expect $s1 '^ERROR: beta = 0 is outside the accepted range \(0, inf\)' -var beta 0
expect $s1 '^ERROR: radius = -2e-5 m is outside the accepted range \(0, inf\)' -var radius -2e-5
expect $s1 '^ERROR: dt = 0 s is outside the accepted range \(0, 1e20\]' -var dt 0
expect $s1 '^ERROR: endDensification = -0.1 is outside the accepted range \(0, inf\)' -var endDensification -0.1
expect $s1 '^ERROR: checkEvery = 0 is not a whole number of steps in \[1, 2147483647\]' -var checkEvery 0
expect $s1 '^ERROR: dumpEvery = 12.5 is not a whole number of steps' -var dumpEvery 12.5
expect $s1 '^ERROR: out holds a space \(between [^ ]*/with and space\)' -var out "$work/with space"
expect sinter/in.sinter '^ERROR: packfile holds a space' -var packfile "$work/pack restart"
# an output directory that cannot be made (a file in its path) stops before the packing
touch "$work/afile"
expect $s1 '^ERROR on proc 0: Cannot open print file [^ ]*/afile/sub/pack.restart.txt.check' -var out "$work/afile/sub"
# packings that cannot sinter (one sphere; no contacts at 2 %) stop when the sintering starts
for packing in "1 0.62" "20 0.02"; do
  set -- $packing
  "$liggghts" -in "$cases/$s1" -var cases "$cases" -log none -var stage pack -var natoms "$1" -var fraction "$2" \
    -var out "$work/pack_$1" > pack.txt 2>&1 || { echo "FAIL: packing $1 spheres at $2"; tail -3 pack.txt; failures=$((failures + 1)); }
done
expect $s1 '^ERROR: the packing [^ ]*/pack_1/pack.restart holds 1 sphere\(s\): the sintering needs at least 2' \
  -var stage sinter -var packfile "$work/pack_1/pack.restart"
expect $s1 '^ERROR: the packing [^ ]*/pack_20/pack.restart has no contacts \(0 per sphere\)' \
  -var stage sinter -var packfile "$work/pack_20/pack.restart"
# the choice lines name the accepted values
grep -q 'integrator Implicit (implicit|explicit|quasistatic)' <("$liggghts" -in "$cases/$s1" -var cases "$cases" -log none -var out "$work/out" -var integrator Implicit 2>&1) ||
  { echo "FAIL: the settings line does not list the integrators"; failures=$((failures + 1)); }
# nothing was made for the refused runs: no stray directory from the path with a space
if ls -d "$work"/with* "$work"/space "$work"/out/pack.restart 2> /dev/null; then
  echo "FAIL: refused runs left files"; failures=$((failures + 1))
fi
((failures == 0)) && echo PASS || { echo "$failures failures"; exit 1; }
