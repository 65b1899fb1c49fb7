#!/usr/bin/env bash
# The benchmark drivers with stand-in programs (shell scripts, seconds): bench/liggghts/run.sh,
# bench/trade/two_spheres.sh, bench/trade/system1.sh and bench/postprocess/run.sh refuse bad options
# (exit status 2, naming the option and the value) and report failed runs with exit status 1 instead of
# printing tables of failed or earlier runs: a run that fails, is killed or writes nothing; --reps given
# before --quick; a --out with a space (LD_PRELOAD, /usr/bin/time's file); load.txt of an earlier run;
# a relative OUT of system1.sh; runs of another binary; an interrupted series generation; sinter-post's
# own error message. One table checked against the stand-ins' numbers.
#   bench_errors.sh REPOSITORY WORK_DIR
set -euo pipefail
repo=$1 work=$2
rm -rf "$work" && mkdir -p "$work/bin"
fail() { echo "FAIL: $*" >&2; exit 1; }
run() { # LOG PROGRAM ARGS...: exit status in $rc, output in LOG
  local log=$1; shift
  rc=0; "$@" > "$log" 2>&1 || rc=$?
}
expect() { # STATUS LOG TEXT
  ((rc == $1)) || { cat "$2"; fail "expected exit status $1, got $rc ($2)"; }
  grep -qF -- "$3" "$2" || { cat "$2"; fail "no '$3' in $2"; }
}
# gnuplot is not under test: a stand-in that reads its script.
printf '#!/usr/bin/env bash\ncat > /dev/null\n' > "$work/bin/gnuplot"
chmod +x "$work/bin/gnuplot"
export PATH=$work/bin:$PATH

# ======== bench/liggghts/run.sh
# Stand-in LIGGGHTS: the blocks summarise.py reads; loop / pair 1.0 / 0.5 s for hertz, 1.5 / 0.6 for
# sintering, 1.2 / 0.3 with tangential off. FAKE_FAIL_OFF / FAKE_FAIL_HERTZ: those runs fail.
fake=$work/fake-liggghts
cat > "$fake" <<'EOF'
#!/usr/bin/env bash
declare -A v
while (($#)); do case $1 in -var) v[$2]=$3; shift 3 ;; *) shift ;; esac; done
n=${v[n]} steps=${v[steps]} atoms=$((v[n] * v[n] * v[n]))
loop=1.0 pair=0.5
[[ ${v[model]} == sintering ]] && loop=1.5 pair=0.6
[[ ${v[model]} == hertz && -n ${FAKE_FAIL_HERTZ:-} ]] && { echo "ERROR: fake failure"; exit 1; }
[[ ${v[tangential]:-} == off ]] && { loop=1.2 pair=0.3; [[ -n ${FAKE_FAIL_OFF:-} ]] && { echo "ERROR: fake failure"; exit 1; }; }
echo "Memory usage per processor = 3.5 Mbytes"
echo "Loop time of 0.01 on 1 procs for 20 steps with $atoms atoms"
echo "Pair  time (%) = 0.005 (50)"
echo "Neighbor list builds = 0"
echo "Loop time of $loop on 1 procs for $steps steps with $atoms atoms"
echo "Pair  time (%) = $pair (50)"
echo "Neighbor list builds = 0"
echo "BENCH contacts $((3 * atoms)) $((3 * atoms))"
EOF
chmod +x "$fake"
export LIGGGHTS_SINTER=$fake SINTER_PLUGIN=$fake LIGGGHTS=$fake
lb=$repo/bench/liggghts/run.sh
n=0
while IFS='|' read -r args msg; do
  n=$((n + 1)); eval "set -- $args"
  run "$work/lrefuse$n.log" "$lb" "$@"
  expect 2 "$work/lrefuse$n.log" "$msg"
done <<EOF
--reps 0 --out $work/lrefused|--reps '0': the number of repetitions must be a whole number >= 1
--reps abc --out $work/lrefused|--reps 'abc'
--out $work/lrefused --reps|--reps needs a value
--reps --out $work/lrefused|--reps needs a value
--parts 5 --out $work/lrefused|--parts '5': unknown part '5' (accepted: 1, 2, 3, 4
--parts '1 1' --out $work/lrefused|part 1 named twice
--parts '' --out $work/lrefused|--parts '': no part
--bogus --out $work/lrefused|unknown option '--bogus'
--out '$work/l refused'|LD_PRELOAD cannot take a path with a space
EOF
[[ ! -e $work/lrefused && ! -e "$work/l refused" ]] || fail "refused options wrote an output directory"
# --reps before --quick counts; failed runs: exit status 1, left out of the medians
run "$work/l1.log" "$lb" --reps 2 --quick --parts 4 --out "$work/l1"
expect 0 "$work/l1.log" "| sintering (all defaults) | 1 | 3000 | 2/2 | 1.5 | 0.6 | 2.5e+03 | 1e+03 | hertz/history | 1.5 | 1.2 | 0 |"
grep -qF "| tangential off | 1 | 3000 | 2/2 | 1.2 | 0.3 | 2e+03 | 500 | sintering (all defaults) | 0.8 | 0.5 | 0 |" "$work/l1.log" ||
  { cat "$work/l1.log"; fail "tangential off row"; }
FAKE_FAIL_OFF=1 run "$work/l2.log" "$lb" --reps 2 --quick --parts 4 --out "$work/l1"
expect 1 "$work/l2.log" "run.sh: 4 run(s) FAILED"
grep -qF "| tangential off | 1 | n/a | 0/2 | n/a | n/a | n/a | n/a | sintering (all defaults) | n/a | n/a | n/a |" "$work/l2.log" ||
  { cat "$work/l2.log"; fail "failed row not n/a"; }
grep -qF "FAILED tangential off + fix nve (part 4, rep 2)" "$work/l2.log" || fail "failed run not named"
# the heading's sphere count from a run that worked, not from the failed first configuration
FAKE_FAIL_HERTZ=1 run "$work/l2b.log" "$lb" --reps 1 --quick --parts 4 --out "$work/l1"
expect 1 "$work/l2b.log" "### Part 4: Cost of the optional ingredients (1000 spheres, n = 10, 200 steps)"
[[ $(wc -l < "$work/l1/load.txt") == 2 ]] || { cat "$work/l1/load.txt"; fail "load.txt kept the earlier run's lines"; }
# part 3 with a space in --out: /usr/bin/time's file read
if [[ -x /usr/bin/time ]]; then
  run "$work/l3.log" "$lb" --reps 1 --quick --parts 3 --out "$work/l 3"
  expect 0 "$work/l3.log" "| hertz/history | 1000, 8000 |"
  ! grep -q '^| hertz/history | 1000, 8000 | n/a' "$work/l3.log" || { cat "$work/l3.log"; fail "peak RSS lost with a space in --out"; }
fi

# ======== bench/trade/two_spheres.sh
# Stand-ins: the refusals of the real runs; FAKE_KILL / FAKE_SILENT: settings whose run is killed / exits 0
# writing nothing.
cat > "$work/fake-two" <<'EOF'
#!/usr/bin/env bash
all="$* "; declare -A v; log=/dev/null
while (($#)); do case $1 in -var) v[$2]=$3; shift 3 ;; -log) log=$2; shift 2 ;; *) shift ;; esac; done
[[ -n ${FAKE_KILL:-} && $all == *"$FAKE_KILL"* ]] && kill -9 $$
[[ -n ${FAKE_SILENT:-} && $all == *"$FAKE_SILENT"* ]] && exit 0
[[ ${v[integrator]} == explicit && ${v[beta]} == 1e17 ]] && { echo "ERROR: explicit normal dashpot unstable"; exit 1; }
[[ ${v[dt]} == 100 || ${v[dt]} == 1000 ]] && [[ ${v[integrator]} == implicit || -n ${v[neckAveraging]:-} ]] &&
  { echo "ERROR: would change by 1.03"; exit 1; }
printf 'Step Time Dt h vn cg fe\n10 3e5 1 0.2 0 0 11\n' > "$log"
echo "t,h" > "${v[out]}"
EOF
cat > "$work/fake-check" <<'EOF'
#!/usr/bin/env bash
[[ -s $2 ]] || { echo "two_sphere_check: cannot read $2" >&2; exit 1; }
echo "two_sphere_check: max relative error 0.01, final relative error 0.001"
EOF
chmod +x "$work/fake-two" "$work/fake-check"
ts=$repo/bench/trade/two_spheres.sh
export LIGGGHTS_SINTER=$work/fake-two TWO_SPHERE_CHECK=$work/fake-check
run "$work/t0.log" "$ts" --quick
expect 2 "$work/t0.log" "unknown option '--quick'"
run "$work/t0.log" "$ts" "$work/t1" "$work/t2"
expect 2 "$work/t0.log" "one output directory at most"
[[ ! -e $work/t1 && ! -e $work/t2 ]] || fail "two_spheres.sh: refused arguments wrote a directory"
run "$work/t1.log" "$ts" "$work/t1"
expect 0 "$work/t1.log" "| implicit dt=1 | ok | 10 | 11 |"
grep -qF "| implicit dt=100 | refused: would change by 1.03 |" "$work/t1.log" || fail "refusal row"
FAKE_SILENT="integrator implicit -var beta 1 -var dt 1 " FAKE_KILL="beta 5e17 " run "$work/t2.log" "$ts" "$work/t1"
expect 1 "$work/t2.log" "two_spheres.sh: 2 failure(s)"
grep -qF "| implicit dt=1 | FAILED: exit status 0 but no thermo rows" "$work/t2.log" || { cat "$work/t2.log"; fail "silent run: the earlier run's numbers reused"; }
grep -qF "| explicit beta=5e17 dt=1 | FAILED: exit status 137" "$work/t2.log" || { cat "$work/t2.log"; fail "killed run not FAILED"; }

# ======== bench/trade/system1.sh
cat > "$work/fake-s1" <<'EOF'
#!/usr/bin/env bash
declare -A v; log=/dev/null
while (($#)); do case $1 in -var) v[$2]=$3; shift 3 ;; -log) log=$2; shift 2 ;; *) shift ;; esac; done
echo "fake" > "$log"
if [[ ${v[stage]} == pack ]]; then echo pack > "${v[packfile]}"; echo "natoms=10" > "${v[packfile]}.txt"; exit 0; fi
[[ -n ${FAKE_FAIL:-} && ${v[integrator]} == "$FAKE_FAIL" ]] && { echo "ERROR: fake failure"; exit 1; }
out=${v[out]}; mkdir -p "$out"
echo "step,time,densification,coordination" > "$out/densification.csv"
for s in 0 1 2 3 4; do echo "$s,$s,$(awk -v s=$s 'BEGIN { print s * 0.0025 }'),6" >> "$out/densification.csv"; done
echo "frames" > "$out/sinter.dump"
echo "steps=4 time=4 forceEvaluations=5" > "$out/summary.txt"
EOF
cat > "$work/fake-s1post" <<'EOF'
#!/usr/bin/env bash
[[ -s $3 ]] || { echo "$3: cannot open" >&2; exit 1; }
{ echo "step,time,n,densification,variance"; for s in 0 1 2 3 4; do echo "$s,$s,10,$(awk -v s=$s 'BEGIN { print s * 0.0025, 0.1 - s * 0.001 }' OFS=,)"; done; } > "$2"
EOF
chmod +x "$work/fake-s1" "$work/fake-s1post"
s1=$repo/bench/trade/system1.sh
export LIGGGHTS_SINTER=$work/fake-s1 SINTER_POST=$work/fake-s1post
run "$work/s0.log" "$s1" "$work/s1" "$work/s2" --quick
expect 2 "$work/s0.log" "one output directory at most"
mkdir -p "$work/cwd"
rc=0; (cd "$work/cwd" && "$s1" rel --quick) > "$work/s1.log" 2>&1 || rc=$?
expect 0 "$work/s1.log" "| explicit beta=1e18 dt=1 | ok | 4 | 5 |"
[[ -f $work/cwd/rel/system1.md && -f $work/cwd/rel/system1_to_0.01/reference/summary.txt ]] || fail "relative OUT: no $work/cwd/rel/system1.md"
rc=0; (cd "$work/cwd" && FAKE_FAIL=explicit "$s1" rel --quick) > "$work/s2.log" 2>&1 || rc=$?
expect 0 "$work/s2.log" "explicit_beta_1e18_dt_1: kept from an earlier invocation"
cp "$work/fake-s1" "$work/fake-s1-other" && echo "# another build" >> "$work/fake-s1-other"
rc=0; (cd "$work/cwd" && LIGGGHTS_SINTER=$work/fake-s1-other "$s1" rel --quick) > "$work/s3.log" 2>&1 || rc=$?
expect 2 "$work/s3.log" "holds runs of another liggghts-sinter"
rc=0; (cd "$work/cwd" && FAKE_FAIL=explicit "$s1" new --quick) > "$work/s4.log" 2>&1 || rc=$?
expect 1 "$work/s4.log" "| explicit beta=1e18 dt=1 | FAILED: exit status 1: ERROR: fake failure"
grep -qF "system1.sh: 1 failure(s)" "$work/s4.log" || { cat "$work/s4.log"; fail "system1.sh: no failure count"; }

# ======== bench/postprocess/run.sh
pb=$work/pbuild/bin
mkdir -p "$pb"
cat > "$pb/sinter-post-gen" <<'EOF'
#!/usr/bin/env bash
# N FRAMES FILE SHRINK ORDER; FAKE_GEN_KILL: killed half way
for ((f = 0; f < $2; ++f)); do printf 'ITEM: TIMESTEP\n%d\n' "$f"; done > "$3"
[[ -n ${FAKE_GEN_KILL:-} ]] && kill -9 $$
exit 0
EOF
cat > "$pb/sinter-post" <<'EOF'
#!/usr/bin/env bash
[[ -n ${FAKE_POST_FAIL:-} ]] && { echo "fake-post: unexpected end of file" >&2; exit 1; }
{ echo "timing: 2 frames"
  for s in "read+parse 0.0100 0.0050" "reference pairs 0.0200 0.0000" "map ids 0 0" "volume 0 0" "variance 0.001 0.001" \
           "theta 0 0.001" "coordination 0 0" "analysis (sum of steps) 0.0020 0.0030"; do
    [[ -n ${FAKE_POST_NOSTEP:-} && $s == "$FAKE_POST_NOSTEP"* ]] || printf '  %-24s %10s %10s\n' "${s% * *}" $(echo "${s#"${s% * *}"}")
  done; } >&2
EOF
chmod +x "$pb/sinter-post" "$pb/sinter-post-gen"
pp=$repo/bench/postprocess/run.sh
p=(-b "$work/pbuild" -n 10 -f 2 -r 3 -w "$work/p w" -o lattice)
n=0
while IFS='|' read -r args msg; do
  n=$((n + 1)); eval "set -- $args"
  run "$work/prefuse$n.log" "$pp" "${p[@]}" "$@"
  expect 2 "$work/prefuse$n.log" "$msg"
done <<'EOF'
-r 0|-r '0': the number of repetitions must be a whole number >= 1
-f 1|-f '1': the number of frames
-n abc|-n 'abc': the number of particles
-t 0|-t '0': the number of threads
-o bogus|-o takes lattice, random, inserted, both or all, not 'bogus'
extra|unexpected argument 'extra'
EOF
FAKE_GEN_KILL=1 run "$work/p1.log" "$pp" "${p[@]}"
expect 1 "$work/p1.log" "sinter-post-gen failed"
[[ -z $(ls -A "$work/p w") ]] || { ls -la "$work/p w"; fail "an interrupted series was left"; }
FAKE_POST_FAIL=1 run "$work/p2.log" "$pp" "${p[@]}"
expect 1 "$work/p2.log" "fake-post: unexpected end of file"
FAKE_POST_NOSTEP=theta run "$work/p3.log" "$pp" "${p[@]}"
expect 1 "$work/p3.log" "no times of 'theta'"
run "$work/p4.log" "$pp" "${p[@]}"
expect 0 "$work/p4.log" "first frame alone: (reference pairs + analysis) / parse time = 2.200 (the set-up is once per series)"
grep -qF "later frames: analysis time / parse time   = 0.600" "$work/p4.log" || { cat "$work/p4.log"; fail "later-frame ratio"; }
# per frame of the series, the set-up included: (0.020 + 0.002 + 0.003) / (0.010 + 0.005)
grep -qF "series of 2 frames: analysis / parse = 1.667 (goal <= 1)" "$work/p4.log" || { cat "$work/p4.log"; fail "series ratio"; }
echo "bench_errors: all checks passed"
