#!/usr/bin/env bash
# Reduced System-1 case end to end: pack 150 equal spheres at 62 %, sinter them to (D - D0)/D0 = 0.05,
# then check the packing fraction, the monotone densification and (if given) that sinter-post reads the dump.
#   reduced_case.sh LIGGGHTS CASES_DIR WORK_DIR [SINTER_POST]
set -euo pipefail
liggghts=$1 cases=$2 work=$3 post=${4:-}
rm -rf "$work" && mkdir -p "$work" && cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

stdbuf -oL "$liggghts" -in "$cases/system1/in.system1" -var cases "$cases" -log "$work/log.liggghts" \
  -var out "$work/run" -var natoms 150 -var fraction 0.62 -var endDensification 0.05 -var checkEvery 50 \
  -var vtkEvery 500 -var maxSteps 20000 > "$work/screen.txt" 2>&1 || { tail -20 "$work/screen.txt"; fail "liggghts-sinter exited with $?"; }

summary=$work/run/pack.restart.txt
[[ -s $summary ]] || fail "no packing summary $summary"
value() { tr ' ' '\n' < "$1" | sed -n "s/^$2=//p"; }
phi=$(value "$summary" fraction); z=$(value "$summary" coordination); n=$(value "$summary" natoms)
echo "packing: natoms $n fraction $phi coordination $z"
[[ $n == 150 ]] || fail "inserted $n spheres, expected 150"
awk -v p="$phi" 'BEGIN { e = p / 0.62 - 1; if (e < 0) e = -e; exit !(e <= 0.005) }' || fail "fraction $phi not within 0.5 % of 0.62"
awk -v z="$z" 'BEGIN { exit !(z >= 3) }' || fail "mean coordination $z < 3: the packing is not connected"

csv=$work/run/densification.csv
[[ -s $csv ]] || fail "no $csv"
awk -F, 'NR > 1 { if (NR > 2 && $3 < last - 1e-12) { print "densification decreases at step " $1 ": " last " -> " $3; bad = 1 }
                  last = $3; rows++ }
         END { if (rows < 3) { print "only " rows " rows"; bad = 1 }
               if (last < 0.05) { print "final densification " last " < 0.05"; bad = 1 }
               print "sintering: " rows " checks, final densification " last; exit bad }' "$csv" || fail "densification"
grep -q '^steps=' "$work/run/summary.txt" || fail "no sintering summary"
ls "$work"/run/vtk/sinter_0.vtk > /dev/null || fail "no VTK dump"

# the CSV starts at step 0, and the CSV and the dump end at the run's last step
steps=$(value "$work/run/summary.txt" steps)
last_dump=$(awk '/^ITEM: TIMESTEP/ { getline; step = $1 } END { print step }' "$work/run/sinter.dump")
[[ $(sed -n 2p "$csv" | cut -d, -f1) == 0 && $(tail -n 1 "$csv" | cut -d, -f1) == "$steps" && $last_dump == "$steps" ]] ||
  fail "densification.csv ($(sed -n 2p "$csv" | cut -d, -f1) .. $(tail -n 1 "$csv" | cut -d, -f1)) or the dump (last $last_dump) do not span steps 0 .. $steps"
# maxSteps ends the run at that step, also between two checks, with the last state in both dumps; a rerun
# into the same out replaces the earlier run's VTK files
sinter_only() {
  "$liggghts" -in "$cases/sinter/in.sinter" -var cases "$cases" -log none -var packfile "$work/run/pack.restart" \
    -var out "$work/short" -var checkEvery 50 -var vtkEvery 100 "$@" > "$work/short.txt" 2>&1 || fail "sinter-only run $*"
}
sinter_only -var maxSteps 130
[[ $(value "$work/short/summary.txt" steps) == 130 ]] || fail "maxSteps 130: ended at step $(value "$work/short/summary.txt" steps)"
sinter_only -var maxSteps 60
vtk_files=$(cd "$work/short/vtk" && ls sinter_[0-9]*.vtk | sort -t_ -k2 -n | tr '\n' ' ')
dump_steps=$(awk '/^ITEM: TIMESTEP/ { getline; printf "%s ", $1 }' "$work/short/sinter.dump")
[[ $vtk_files == "sinter_0.vtk sinter_60.vtk " && $dump_steps == "0 50 60 " ]] ||
  fail "maxSteps 60 after 130: VTK files '$vtk_files', dump steps '$dump_steps'"

if [[ -n $post ]]; then
  "$post" --csv "$work/post.csv" --dt 5 "$work/run/sinter.dump" || fail "sinter-post failed"
  frames=$(grep -c '^ITEM: TIMESTEP' "$work/run/sinter.dump")
  rows=$(($(wc -l < "$work/post.csv") - 1))
  [[ $rows == "$frames" ]] || fail "sinter-post wrote $rows rows for $frames frames"
  awk -F, 'NR == 1 { if ($4 != "densification") bad = 1 } NR > 1 { if ($3 != 150) bad = 1; last = $4 }
           END { if (last < 0.04) bad = 1; print "sinter-post: final densification " last; exit bad }' \
    "$work/post.csv" || fail "sinter-post CSV"
fi
echo "PASS"
