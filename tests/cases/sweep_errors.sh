#!/usr/bin/env bash
# scripts/sweep.sh with stand-in LIGGGHTS and sinter-post programs (shell scripts writing 5-frame runs, seconds):
# bad arguments refused with messages naming them, leaving nothing; a results directory it did not write
# refused, a legacy one accepted; --dry-run writes nothing; a figure named twice counted once; a failed
# post-processing (cut dump), a failed run, a failed packing (/bin/false) and a missing lost.txt reported
# with exit status 1 and left out of the figures and means (excluded.txt); a rerun counts failed runs
# apart; a run losing > 1 % of its spheres redone in the same invocation, an interrupted redo resumed as a
# redo; --no-retry run names; the lock; SIGTERM stops the jobs; a user's file in a run directory kept.
#   sweep_errors.sh REPOSITORY WORK_DIR
set -euo pipefail
repo=$1 work=$2
sweep=$repo/scripts/sweep.sh
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# ---- stand-ins. FAKE_FAIL_RUN / FAKE_LOSE / FAKE_SLEEP: seeds whose run fails / loses 10 of 100 spheres
# (unless displacement 0.002) / sleeps.
fake=$work/fake-liggghts
cat > "$fake" <<'EOF'
#!/usr/bin/env bash
all="$*"; declare -A v; log=/dev/null
while (($#)); do case $1 in -var) v[$2]=$3; shift 3 ;; -log) log=$2; shift 2 ;; *) shift ;; esac; done
echo "fake pid $$: $all" > "$log"
seed=$(sed -n 's/.*seed\([0-9]*\).*/\1/p' <<< "${v[packfile]}")
if [[ ${v[stage]:-} == pack ]]; then
  echo "natoms=100 fake" > "${v[packfile]}"; echo "natoms=100 fake" > "${v[packfile]}.txt"; exit 0
fi
out=${v[out]}
[[ " ${FAKE_SLEEP:-} " == *" $seed "* ]] && { sleep 30 & wait; }
[[ " ${FAKE_FAIL_RUN:-} " == *" $seed "* ]] && { echo "ERROR: fake failure of seed $seed"; exit 1; }
nend=100; [[ " ${FAKE_LOSE:-} " == *" $seed "* && ${v[displacement]:-} != 0.002 ]] && nend=90
echo "step,time,densification,coordination" > "$out/densification.csv"
for s in 0 1 2 3 4; do
  n=100; ((s == 4)) && n=$nend
  printf 'ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\n' "$s" "$n" >> "$out/sinter.dump"
  echo "$s,$((s * 3)),$s,6" >> "$out/densification.csv"
done
echo "steps=4 time=12 densification=0.1 atoms_start=100 atoms_end=$nend dt=1 integrator=fake" > "$out/summary.txt"
EOF
fakepost=$work/fake-post
cat > "$fakepost" <<'EOF'
#!/usr/bin/env bash
# --intersect --csv FILE --dt DT DUMP: a row per complete frame (TIMESTEP, step, NUMBER OF ATOMS, n)
csv=$3 dt=$5 dump=$6
awk -v dt="$dt" 'BEGIN { print "step,time,n,densification,variance,theta_mean_deg,coordination_mean" }
  /^ITEM: TIMESTEP/ { getline s; if (getline h <= 0 || getline n <= 0) { bad = 1; exit } 
    printf "%d,%g,%d,%g,%g,1,6\n", s, s * dt, n, s * 0.025, 0.1 - s * 0.001 - n * 1e-5 }
  END { exit bad }' "$dump" > "$csv" || { echo "$dump: unexpected end of file" >&2; exit 1; }
EOF
chmod +x "$fake" "$fakepost"
export LIGGGHTS_SINTER=$fake SINTER_POST=$fakepost
run() { # LOG ARGS...: sweep.sh's exit status in $rc, its output in LOG
  local log=$1; shift
  rc=0; "$sweep" "$@" > "$log" 2>&1 || rc=$?
}
expect() { # STATUS LOG TEXT: exit status and a message
  ((rc == $1)) || { cat "$2"; fail "expected exit status $1, got $rc ($2)"; }
  grep -qF -- "$3" "$2" || { cat "$2"; fail "no '$3' in $2"; }
}
q=(--quick fig11 --jobs 1)
runs_of() { echo "$1/quick/runs/massless/s1_n150_seed$2_R40um_T1050C_eta0.001"; }

# ---- 3, 11, paths: refused with status 2, naming the value and what is accepted; nothing written
n=0
while IFS='|' read -r args msg; do
  n=$((n + 1)); eval "set -- $args"
  run "$work/refuse$n.log" "$@" --results "$work/refused"
  expect 2 "$work/refuse$n.log" "$msg"
  [[ ! -e $work/refused ]] || fail "refused arguments ($args) wrote $work/refused"
done <<'EOF'
--quick fig11 --regimes masless|unknown regime 'masless' (accepted: massless, massive, paperbeta, qs, inertia, explicit, paper)
--quick fig11 --regimes ,massless|--regimes ',massless': an empty regime name
--quick fig11 --regimes massless,|an empty regime name
--quick fig11 --regimes 'mass less'|unknown regime 'mass less'
--quick fig11 --regimes ../massless|unknown regime '../massless'
--quick fig11 --jobs 0|--jobs '0': the number of LIGGGHTS processes side by side must be a whole number >= 1
--quick fig11 --jobs -1|--jobs '-1'
--quick fig11 --jobs abc|--jobs 'abc'
--quick fig11 --jobs 1.5|--jobs '1.5'
--quick fig11 --jobs --dry-run|--jobs needs a value
--quick fig11 --jobs|--jobs needs a value
fig14|unknown argument 'fig14'
EOF
for opt in --regimes --jobs --results; do
  run "$work/refuse_end.log" --quick fig11 $opt
  expect 2 "$work/refuse_end.log" "$opt needs a value"
done
run "$work/refuse_empty.log" --quick fig11 --results ""
expect 2 "$work/refuse_empty.log" "--results '': an empty directory name"
run "$work/refuse_space.log" --quick fig11 --results "$work/a b"
expect 2 "$work/refuse_space.log" "a path with spaces"
[[ ! -e "$work/a b" ]] || fail "--results with a space created it"
rc=0; (unset SWEEP_RESULTS; "$sweep" --job sinter massless x y) > "$work/job.log" 2>&1 || rc=$?
expect 2 "$work/job.log" "--job is internal"

# ---- 2: a directory sweep.sh did not write is refused and left alone; --dry-run writes nothing
mkdir -p "$work/user/quick" && echo mine > "$work/user/quick/notes.txt"
run "$work/user.log" "${q[@]}" --results "$work/user"
expect 2 "$work/user.log" "was not written by sweep.sh"
[[ $(ls -A "$work/user/quick") == notes.txt && $(cat "$work/user/quick/notes.txt") == mine ]] || fail "user's directory changed"
run "$work/dry.log" "${q[@]}" --dry-run --results "$work/dry"
expect 0 "$work/dry.log" "3 to do"
[[ ! -e $work/dry ]] || fail "--dry-run wrote $work/dry"
mkdir -p "$work/legacy/quick/packings" "$work/legacy/quick/runs" "$work/legacy/quick/fig11"
echo log > "$work/legacy/quick/sweep.log"
run "$work/legacy.log" "${q[@]}" --regimes massless --dry-run --results "$work/legacy"
expect 0 "$work/legacy.log" "3 sintering runs"
[[ ! -e $work/legacy/quick/.sweep ]] || fail "--dry-run wrote the marker"

# ---- a clean sweep; 5: a figure named twice counts once
run "$work/ok.log" "${q[@]}" fig11 --regimes massless,massless --results "$work/ok"
expect 0 "$work/ok.log" "all 3 packings and 3 runs done and post-processed"
[[ -f $work/ok/quick/.sweep ]] || fail "no marker $work/ok/quick/.sweep"
[[ $(tail -n +2 "$work/ok/quick/fig11/massless.csv" | wc -l) == 15 ]] || fail "fig11 named twice: not 3 curves of 5 rows"
grep -q '^packings (mean of 3),' "$work/ok/quick/fig11/massless-mean.csv" || fail "no mean of 3"
[[ ! -s $work/ok/quick/fig11/massless-mean/excluded.txt ]] || fail "excluded.txt not empty"
run "$work/ok2.log" "${q[@]}" --regimes massless --results "$work/ok"
expect 0 "$work/ok2.log" "3 sintering runs: 3 done, 0 to do"
# a marked directory is accepted with other entries at its top
echo mine > "$work/ok/quick/notes.txt"
run "$work/ok3.log" "${q[@]}" --regimes massless --results "$work/ok"
expect 0 "$work/ok3.log" "0 to do"

# ---- 1: a cut dump: post-processing fails, the run is reported and left out of the figure and the mean
cp -a "$work/ok" "$work/cut"
r=$(runs_of "$work/cut" 10009)
head -n 9 "$r/sinter.dump" > "$r/d" && mv "$r/d" "$r/sinter.dump" && rm "$r/post.csv"
run "$work/cut.log" "${q[@]}" --regimes massless --results "$work/cut"
expect 1 "$work/cut.log" "massless/s1_n150_seed10009_R40um_T1050C_eta0.001: sinter-post failed (exit status 1)"
grep -qF "unexpected end of file" "$work/cut.log" || fail "sinter-post's message not shown"
[[ ! -e $r/post.csv ]] || fail "a partial post.csv was left"
! grep -q '^packing 10009,' "$work/cut/quick/fig11/massless.csv" || fail "the failed run is in the figure CSV"
grep -q '^packings (mean of 2 of 3),' "$work/cut/quick/fig11/massless-mean.csv" || fail "mean label does not say 2 of 3"
grep -q '^packing 10009: sinter-post failed' "$work/cut/quick/fig11/massless-mean/excluded.txt" || fail "excluded.txt misses the run"
# post.csv rows != dump frames (a frame more in the dump than in post.csv): recomputed, a complete one accepted
r=$(runs_of "$work/ok" 10007)
sed -i '$d' "$r/post.csv"
run "$work/rows.log" "${q[@]}" --regimes massless --results "$work/ok"
expect 0 "$work/rows.log" "all 3 packings and 3 runs"
[[ $(wc -l < "$r/post.csv") == 6 ]] || fail "incomplete post.csv not redone"

# ---- 6: a failed run: exit 1, listed, excluded from the mean; a rerun counts it as failed, not to do;
# a user's file in its directory survives --retry-failed
FAKE_FAIL_RUN=10037 run "$work/frun.log" "${q[@]}" --regimes massless --results "$work/frun"
expect 1 "$work/frun.log" "massless/s1_n150_seed10037_R40um_T1050C_eta0.001: failed: ERROR: fake failure of seed 10037"
grep -q '^packing 10037: failed' "$work/frun/quick/fig11/massless-mean/excluded.txt" || fail "excluded.txt misses the failed run"
grep -q '^packings (mean of 2 of 3),' "$work/frun/quick/fig11/massless-mean.csv" || fail "mean label does not say 2 of 3"
FAKE_FAIL_RUN=10037 run "$work/frun2.log" "${q[@]}" --regimes massless --results "$work/frun"
expect 1 "$work/frun2.log" "3 sintering runs: 2 done, 0 to do, 1 failed earlier (kept; --retry-failed reruns them)"
r=$(runs_of "$work/frun" 10037)
echo mine > "$r/notes.txt"
run "$work/frun3.log" "${q[@]}" --regimes massless --retry-failed --results "$work/frun"
expect 0 "$work/frun3.log" "1 to do"
[[ $(cat "$r/notes.txt") == mine && -s $r/summary.txt && ! -e $r/FAILED ]] || fail "retry lost notes.txt or did not rerun"
grep -q '^packings (mean of 3),' "$work/frun/quick/fig11/massless-mean.csv" || fail "mean not of 3 after the retry"

# ---- 4: failed packings (LIGGGHTS /bin/false): no lost.txt anywhere; reported, exit 1, not 'unbound' or silent
LIGGGHTS_SINTER=/bin/false run "$work/false.log" "${q[@]}" --regimes massless --results "$work/false"
expect 1 "$work/false.log" "3 of 3 packings and 3 of 3 runs failed, skipped or unusable"
grep -qF "packing s1_n150_seed10007: failed: LIGGGHTS exited with status 1" "$work/false.log" || fail "packing failure not named"
grep -qF "skipped: no packing s1_n150_seed10009" "$work/false.log" || fail "skipped run not named"
grep -qF "0 runs lost 0 spheres" "$work/false.log" || fail "no lost line"

# ---- 7: a run losing 10 % of its spheres is redone at once with displacement 0.002
FAKE_LOSE=10007 run "$work/lose.log" "${q[@]}" --regimes massless --results "$work/lose"
expect 0 "$work/lose.log" "REDO     massless/s1_n150_seed10007_R40um_T1050C_eta0.001 with displacement 0.002 (lost 10 of 100"
r=$(runs_of "$work/lose" 10007)
[[ -s $r.coarse/summary.txt && -s $r/refined && $(cat "$r/lost.txt") == 0 ]] || fail "redo not done in the same invocation"
grep -q 'displacement 0.002' "$r/log.liggghts" || fail "redo not run with displacement 0.002"
[[ ! -e $(runs_of "$work/lose" 10009).coarse ]] || fail "a run without losses was redone"
# interrupted redo (only the start of the redone run left): resumed as a redo
find "$r" -mindepth 1 ! -name screen.txt -exec rm -rf {} +
FAKE_LOSE=10007 run "$work/lose2.log" "${q[@]}" --regimes massless --results "$work/lose"
expect 0 "$work/lose2.log" "1 to do"
grep -q 'displacement 0.002' "$r/log.liggghts" && [[ -s $r/refined ]] || fail "interrupted redo not resumed as a redo"

# ---- 8: --no-retry runs have names of their own
run "$work/noretry.log" "${q[@]}" --regimes massless,qs --no-retry --dry-run --results "$work/ok"
expect 0 "$work/noretry.log" "sinter massless s1_n150_seed10007_R40um_T1050C_eta0.001_noretry "
grep -qF "sinter qs s1_n150_seed10007_R40um_T1050C_eta0.001 " "$work/noretry.log" || fail "qs name changed by --no-retry"
grep -qF "6 sintering runs: 0 done, 6 to do" "$work/noretry.log" || fail "--no-retry runs taken as done"

# ---- 9: the lock
mkdir -p "$work/locked/quick"
(exec 9>> "$work/locked/quick/.lock"; flock 9; echo 4242 > "$work/locked/quick/.lock"; exec sleep 20) &
holder=$!
# (until the holder has the lock: a fixed wait lost the race on a loaded machine)
for _ in $(seq 100); do grep -qs 4242 "$work/locked/quick/.lock" && break; sleep 0.1; done
run "$work/locked.log" "${q[@]}" --regimes massless --results "$work/locked"
kill "$holder" 2> /dev/null || true; wait "$holder" 2> /dev/null || true
expect 2 "$work/locked.log" "in use by another sweep.sh (pid 4242)"

# ---- 10: SIGTERM stops sweep.sh and its jobs
FAKE_SLEEP=10007 "$sweep" "${q[@]}" --regimes massless --results "$work/term" > "$work/term.log" 2>&1 &
spid=$!
r=$(runs_of "$work/term" 10007)
for _ in $(seq 100); do grep -qs 'fake pid' "$r/log.liggghts" && break; sleep 0.1; done
fpid=$(sed -n 's/^fake pid \([0-9]*\):.*/\1/p' "$r/log.liggghts")
[[ -n $fpid ]] || fail "the stand-in run did not start"
kill -TERM "$spid"
rc=0; wait "$spid" || rc=$?
expect 143 "$work/term.log" "interrupted (SIGTERM)"
for _ in $(seq 50); do kill -0 "$fpid" 2> /dev/null || break; sleep 0.1; done
! kill -0 "$fpid" 2> /dev/null || { kill "$fpid"; fail "the LIGGGHTS stand-in survived SIGTERM to sweep.sh"; }
echo "PASS"
