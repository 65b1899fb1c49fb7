#!/usr/bin/env bash
# scripts/run_case.sh: bad arguments are refused (exit 2, a message naming them) before anything is
# touched; a non-empty directory it did not write is refused and kept; the user's -var come before
# --quick's; frame times between the checks (dumpEvery not a multiple of checkEvery) are filled in;
# its own output directory is cleared by the next run, but not with a foreign file in it.
#   run_case_script.sh ROOT LIGGGHTS SINTER_POST WORK_DIR
set -euo pipefail
root=$1 work=$4
export LIGGGHTS_SINTER=$2 SINTER_POST=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
run() { "$root/scripts/run_case.sh" "$@" > "$work/out.txt" 2>&1; }
# refuse ARGS... MESSAGE: exit status 2 and MESSAGE in the output
refuse() {
  local msg=${*: -1} rc=0
  run "${@:1:$#-1}" || rc=$?
  [[ $rc == 2 ]] || { cat "$work/out.txt"; fail "run_case.sh ${*:1:$#-1}: exit status $rc, expected 2"; }
  grep -qF -- "$msg" "$work/out.txt" || { cat "$work/out.txt"; fail "run_case.sh ${*:1:$#-1}: no '$msg'"; }
}

mkdir -p "$work/mine" && echo important > "$work/mine/thesis.txt"
refuse --quick --out "$work/mine" "--out $work/mine: the directory is not empty and was not written by run_case.sh"
refuse --quick --out "$work/mine" -var integrator bad "-var integrator bad: accepted values are"
[[ $(cat "$work/mine/thesis.txt") == important && $(ls -A "$work/mine") == thesis.txt ]] || fail "--out DIR changed"
refuse --quick --out "$work/new" -var natoms "-var needs NAME VALUE"
refuse --quick --out -var natoms 60 "--out needs a directory" # (not an option as its directory)
refuse --quick --out "--out needs a directory"
refuse --quick --out "$work/new" -var out "$work/other" "-var out $work/other: the output directory is set with --out"
refuse --quick --out "$work/new" -var stage pack "-var stage pack: run_case.sh runs stage all only"
refuse --quick --out "$work/new" -var timestepping adapt "-var timestepping adapt: accepted values are adaptive fixed"
[[ ! -e $work/new && ! -e $work/other ]] || fail "a refused run created its directory"

# 60 spheres (not --quick's 150), frames every 20 steps between the checks every 31
run --quick --out "$work/new" -var natoms 60 -var endDensification 0.03 -var dumpEvery 20 ||
  { cat "$work/out.txt"; fail "run_case.sh exited with $?"; }
grep -q '^  packing: natoms 60 ' "$work/out.txt" || { cat "$work/out.txt"; fail "-var natoms 60 not used"; }
[[ -f $work/new/.run_case ]] || fail "no marker .run_case"
# the time of every frame: the steps' dt summed (dt.csv: step n, dt of step n+1; the first step 0.015625 s)
awk -F, 'NR == FNR { if (FNR > 1) d[$1 + 1] = $2; next }
  FNR > 1 { t = 0; for (k = 1; k <= $1; k++) t += (k == 1 ? 0.015625 : d[k])
            if ($2 == "" || (t - $2) ^ 2 > 1e-18 * t ^ 2) { print "step " $1 ": time \"" $2 "\", dt.csv gives " t; bad = 1 }
            n++; if ($1 % 31) between++ }
  END { if (between < 3) { print "only " between " frames between checks"; bad = 1 }
        print n " frames (" between " between checks) with their times"; exit bad }' \
  "$work/new/dt.csv" "$work/new/post.csv" || fail "post.csv times"

echo notes > "$work/new/notes.txt"
refuse --quick --out "$work/new" "holds entries that run_case.sh did not write (notes.txt)"
[[ -s $work/new/post.csv ]] || fail "the refused run removed post.csv"
rm "$work/new/notes.txt"
run --quick --out "$work/new" -var natoms 60 -var endDensification 0.01 ||
  { cat "$work/out.txt"; fail "rerun into its own directory: exit status $?"; }
grep -q 'clearing the outputs of an earlier run_case.sh' "$work/out.txt" || fail "rerun: no 'clearing' message"
echo "PASS"
