#!/usr/bin/env bash
# Parameter sweeps reproducing the figures of Wang & Chen (2012), Acta Mech. Sin. 28, Figs. 3-13.
#
#   scripts/sweep.sh [options] FIGURE...
#     FIGURE: fig3 fig4 fig5 (Figs. 5-6) fig7 fig8 fig9 (Figs. 9-10) fig11 fig12 fig13 all
#   options:
#     --quick            small mode: 1/8 of the particles, to (D-D0)/D0 = 0.10 (a smoke test in minutes)
#     --regimes LIST     comma-separated, default massless,massive:
#                          massless the massless limit (real masses): fix sinter/implicit (-var integrator
#                                   quasistatic), beta = 1, CG tolerance 1e-6, with fix sinter/adapt:
#                                   dt = DT = 64 s scaled with tau ~ R^4/Delta_b(T) (fixed DT is within 0.1 %
#                                   of dt -> 0 in D(t) on System 1, bench/trade/system1.sh), except that the
#                                   step is cut so that no particle moves more than 0.01 radii in one step
#                                   (nearly free mechanisms: loose packings, eta = 0, some packings at the
#                                   start); the run starts at DT/4096 and doubles the step up to DT. The
#                                   bound acts on the next step (it judges the last step's velocities), so a
#                                   sudden event can move a particle further in one step: such a step is
#                                   solved again with half the step until no particle moves more than 0.05
#                                   radii (fix sinter/implicit retry yes, maxDisplacement 0.05; see
#                                   --no-retry); RUN/dt.csv logs every step. A run that still loses more
#                                   than 1 % of its spheres is redone once with displacement 0.002 (first
#                                   attempt kept as RUN.coarse)
#                          massive  inertia, integrated without numerical lag: fix sinter/implicit with
#                                   beta = 1e19 for every case (one beta for all, as in the paper), fixed
#                                   dt = DT: on System 1 at 22 um / 1050 C the densification lags the
#                                   massless one by 12 % at 60000 s (time to 0.34: +8 %); the inertial lag
#                                   falls like beta Delta_b^2 / R^5 (larger R, lower T)
#                          paperbeta the paper's beta = 1e12 where it runs stably: as massless (fix
#                                   sinter/implicit, adaptive step) with beta = 1e12; its inertial lag is
#                                   ~1e-7 of the massive regime's, so it reproduces the massless curves
#                          qs       the older "quasi-static" regime: implicit per-contact dashpot, dt = 5 s
#                                   scaled with tau, beta = 6.25e14 (dt/5 s)^2 (22 um/R)^3 (bounds the
#                                   first-step overlap jump of a new contact to ~0.01 R; maxOverlapChange 2);
#                                   15 % off the massless limit in D(t) (the per-contact dashpot relaxes the
#                                   coupled contacts like one Jacobi sweep per step; docs/cases.md)
#                          inertia  as qs with beta = 1e19 for every case: inertia plus that dashpot lag
#                          explicit as inertia but with the paper's explicit dashpot (stops with an error
#                                   where c dt / m > 2)
#                          paper    beta = 1e12, dt = 1 s (the paper's), implicit dashpot (explicit is unstable
#                                   at once), default maxOverlapChange 1 (which stops it); capped at 400000 steps
#     --no-retry         massless and paperbeta without the retried steps, as the sweeps in docs/results.md
#                          were run: the solver refuses a step only when a particle would move 1 radius
#     --jobs N           LIGGGHTS processes side by side (default: number of cores)
#     --results DIR      default results/ in the repository (gitignored)
#     --dry-run          list the runs, run nothing
#   The sweep runs a private copy of build/bin/liggghts-sinter (DIR/bin, provenance in DIR/bin/provenance.txt),
#   refreshed when the build changed; runs already done are not redone.
#   Every run is skipped when its summary exists (delete the run directory to redo it); failed runs are
#   marked FAILED (with the error) and retried only with --retry-failed.
#
# Layout: DIR/packings/KEY/pack.restart (+ .txt summary), DIR/runs/REGIME/NAME/{sinter.dump,vtk/,
# densification.csv,summary.txt,post.csv}, DIR/FIGURE/REGIME.csv (all curves of the figure, first column
# the curve label) and DIR/FIGURE/REGIME/*.png (postprocess/plot; scripts/sweep_plot.sh if it is missing).
# Needs build/bin/liggghts-sinter; sinter-post from build/bin or /work/build-post/bin (or $SINTER_POST);
# PNGs with gnuplot.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
liggghts=${LIGGGHTS_SINTER:-$root/build/bin/liggghts-sinter}

find_post() {
  local p
  for p in "${SINTER_POST:-}" "$root/build/bin/sinter-post" /work/build-post/bin/sinter-post; do
    [[ -n $p && -x $p ]] && { echo "$p"; return; }
  done
  command -v sinter-post || true
}

# sinter-post on one run directory, unless its post.csv is complete (one row per dumped frame). With
# --intersect: spheres lost by the run (leaving the box) are dropped from the measures; their number is
# written to DIR/lost.txt.
postprocess_run() {
  local dir=$1 post dt frames rows
  post=$(find_post); [[ -n $post && -s $dir/sinter.dump ]] || return 0
  frames=$(grep -c '^ITEM: TIMESTEP' "$dir/sinter.dump")
  rows=$(($( (cat "$dir/post.csv" 2> /dev/null || true) | wc -l) - 1))
  [[ $rows == "$frames" ]] && return 0
  dt=$(sed -n 's/.* dt=\([^ ]*\) .*/\1/p' "$dir/summary.txt")
  "$post" --intersect --csv "$dir/post.csv" --dt "$dt" "$dir/sinter.dump" 2> "$dir/post.err" || return 0
  # the time column from the run's own log (densification.csv, written at the dumped steps): with an
  # adaptive time step (massless regime) step x dt is not the simulated time
  [[ -s $dir/densification.csv ]] && "$root/scripts/logged_times.sh" "$dir/densification.csv" "$dir/post.csv"
  awk -F, 'NR == 2 { n0 = $3 } END { print n0 - $3 }' "$dir/post.csv" > "$dir/lost.txt"
}

# ---------------------------------------------------------------- one job (called through xargs)
# job pack KEY SYSTEM ARGS...   |   job sinter REGIME NAME PACKKEY ARGS...
if [[ ${1:-} == --job ]]; then
  shift
  kind=$1; shift
  results=$SWEEP_RESULTS
  if [[ $kind == pack ]]; then
    key=$1 system=$2; shift 2
    dir=$results/packings/$key
    [[ -s $dir/pack.restart.txt ]] && exit 0
    rm -rf "$dir" && mkdir -p "$dir"
    start=$(date +%s)
    if stdbuf -oL "$liggghts" -in "$root/cases/$system/in.$system" -var cases "$root/cases" -var stage pack \
        -var out "$dir" -var packfile "$dir/pack.restart" "$@" -log "$dir/log.liggghts" > "$dir/screen.txt" 2>&1; then
      echo "packed   $key ($(($(date +%s) - start)) s): $(cat "$dir/pack.restart.txt")"
    else
      echo "FAILED   packing $key: $(grep -a -m1 ERROR "$dir/screen.txt" || tail -1 "$dir/screen.txt")"
      exit 0
    fi
    exit 0
  fi
  regime=$1 name=$2 packkey=$3; shift 3
  dir=$results/runs/$regime/$name
  # A massless run that lost more than 1 % of its spheres (a fast event moved spheres far in one step before
  # the displacement bound, which acts on the next step, cut it; they drift out of the box) is redone once with
  # a 5x tighter bound (displacement 0.002); the first attempt is kept as NAME.coarse, the redone run has a
  # file 'refined'.
  refine=""
  if [[ $regime == massless && -s $dir/summary.txt && ! -e $dir/refined && -s $dir/lost.txt ]] &&
     awk -v l="$(cat "$dir/lost.txt")" '{ for (k = 1; k <= NF; k++) if ($k ~ /^atoms_start=/) n = substr($k, 13) }
       END { exit !(l > 0.01 * n) }' "$dir/summary.txt"; then
    refine=1
    rm -rf "$dir.coarse" && mv "$dir" "$dir.coarse"
    args=() prev=""
    for a in "$@"; do [[ $prev == displacement ]] && a=0.002; args+=("$a"); prev=$a; done
    set -- "${args[@]}"
    echo "REDO     $regime/$name with displacement 0.002 (lost $(cat "$dir.coarse/lost.txt") spheres)"
  fi
  [[ -s $dir/summary.txt ]] && exit 0
  [[ -e $dir/FAILED && -z ${SWEEP_RETRY:-} ]] && exit 0
  pack=$results/packings/$packkey/pack.restart
  [[ -s $pack.txt ]] || { echo "SKIPPED  $regime/$name: no packing $packkey"; exit 0; }
  rm -rf "$dir" && mkdir -p "$dir"
  [[ -n $refine ]] && echo "displacement 0.002 (the run with 0.01 lost spheres: $dir.coarse)" > "$dir/refined"
  start=$(date +%s)
  if stdbuf -oL "$liggghts" -in "$root/cases/sinter/in.sinter" -var cases "$root/cases" -var packfile "$pack" \
      -var out "$dir" "$@" -log "$dir/log.liggghts" > "$dir/screen.txt" 2>&1; then
    postprocess_run "$dir"
    done_count=$(find "$results/runs" -name summary.txt | wc -l)
    echo "done     $regime/$name ($(($(date +%s) - start)) s, $done_count runs done): $(cat "$dir/summary.txt" | cut -d' ' -f1-3)"
  else
    { grep -a -m1 -A2 ERROR "$dir/screen.txt" || tail -3 "$dir/screen.txt"; } > "$dir/FAILED"
    echo "FAILED   $regime/$name ($(($(date +%s) - start)) s): $(head -c 300 "$dir/FAILED")"
  fi
  exit 0
fi

# ---------------------------------------------------------------- options
quick="" regimes=massless,massive jobs=$(nproc) results=$root/results dry="" retry=1 figures=()
while (($#)); do
  case $1 in
    --quick) quick=1 ;;
    --regimes) regimes=$2; shift ;;
    --jobs) jobs=$2; shift ;;
    --results) results=$2; shift ;;
    --dry-run) dry=1 ;;
    --no-retry) retry="" ;;
    --retry-failed) export SWEEP_RETRY=1 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    fig3|fig4|fig5|fig6|fig7|fig8|fig9|fig10|fig11|fig12|fig13) figures+=("$1") ;;
    all) figures+=(fig3 fig4 fig5 fig7 fig8 fig9 fig11 fig12 fig13) ;;
    *) echo "sweep.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
((${#figures[@]})) || { echo "sweep.sh: name a figure (fig3 ... fig13) or all; see --help" >&2; exit 2; }
[[ -x $liggghts ]] || { echo "sweep.sh: $liggghts not built (cmake --build build)" >&2; exit 1; }
[[ -n $quick ]] && results=$results/quick
mkdir -p "$results/bin"
# a private copy of the executable, so that a rebuild during the sweep neither breaks nor mixes its runs
if ! cmp -s "$liggghts" "$results/bin/liggghts-sinter"; then
  cp "$liggghts" "$results/bin/liggghts-sinter.new" && mv "$results/bin/liggghts-sinter.new" "$results/bin/liggghts-sinter"
  echo "$(date -u +%FT%TZ) copied $liggghts ($(sha256sum < "$liggghts" | cut -c1-16), repository at $(git -C "$root" rev-parse --short HEAD 2> /dev/null))" >> "$results/bin/provenance.txt"
fi
export SWEEP_RESULTS=$results LIGGGHTS_SINTER=$results/bin/liggghts-sinter

# sizes of the systems and the end of the runs
if [[ -n $quick ]]; then n1=150 n2=150 n3=150 endDens=0.10 every=100
else n1=1185 n2=1200 n3=1200 endDens=0.34 every=400; fi
seeds=(10007 10009 10037)

# ---------------------------------------------------------------- the runs of each figure
# Each line of the plan: FIGURE|LABEL|PACKKEY|SYSTEM|PACKARGS|RADIUS|TEMPERATURE|ETA
plan=()
add() { plan+=("$1|$2|$3|$4|$5|$6|$7|$8"); }
s1key() { echo "s1_n${n1}_seed$1"; }
s1args() { echo "-var natoms $n1 -var seed $1"; }
for fig in "${figures[@]}"; do
  case $fig in
    fig3) for r in 22 30 40 50; do add fig3 "R ${r} um" "$(s1key 10007)" system1 "$(s1args 10007)" ${r}e-6 1323.15 0.001; done ;;
    fig4) for r in 22 30 40 50 60 70; do add fig4 "R ${r} um" "$(s1key 10007)" system1 "$(s1args 10007)" ${r}e-6 1323.15 0.001; done ;;
    fig5|fig6) for e in 0.001 0.01 0.05 0.1 0.4 0.8 2; do add fig5 "eta $e" "$(s1key 10007)" system1 "$(s1args 10007)" 22e-6 1323.15 $e; done ;;
    fig7) for e in 0 0.001 0.01 0.1 0.2; do add fig7 "eta $e" "$(s1key 10007)" system1 "$(s1args 10007)" 50e-6 1323.15 $e; done ;;
    fig8) for e in 0.01 0.1 0.2 2; do add fig8 "eta $e" "$(s1key 10007)" system1 "$(s1args 10007)" 22e-6 1323.15 $e; done ;;
    fig9|fig10) for t in 850 950 1050; do add fig9 "T ${t} C" "$(s1key 10007)" system1 "$(s1args 10007)" 22e-6 $(awk -v t=$t 'BEGIN{print t+273.15}') 0.001; done ;;
    fig11) for s in "${seeds[@]}"; do add fig11 "packing $s" "$(s1key $s)" system1 "$(s1args $s)" 40e-6 1323.15 0.001; done ;;
    fig12) for sd in 0.02 0.06 0.08; do for s in "${seeds[@]}"; do
             add fig12 "sd $sd seed $s" "s2_n${n2}_sd${sd}_seed$s" system2 "-var natoms $n2 -var spread $sd -var seed $s" 22e-6 1323.15 0.4
           done; done ;;
    fig13) for phi in 0.50 0.52 0.56 0.60; do for s in "${seeds[@]}"; do
             add fig13 "phi $phi seed $s" "s3_n${n3}_phi${phi}_seed$s" system3 "-var natoms $n3 -var fraction $phi -var seed $s" 22e-6 1323.15 0.2
           done; done ;;
  esac
done

# time step and mass scaling of a regime for radius R [m] and temperature T [K] (see the header)
regime_args() { # REGIME R T
  awk -v reg="$1" -v R="$2" -v T="$3" -v every="$every" -v endDens="$endDens" -v retry="$retry" 'BEGIN {
    kB = 1.380649e-23; Rgas = 8.314462618
    db = 1.18e-29 * 5.12e-15 * exp(-1.05e5 / (Rgas * T)) / (kB * T)
    db0 = 1.18e-29 * 5.12e-15 * exp(-1.05e5 / (Rgas * 1323.15)) / (kB * 1323.15)
    dt = 5 * (R / 22e-6)^4 * db0 / db
    beta = 6.25e14 * (dt / 5)^2 * (22e-6 / R)^3; integ = "implicit"; maxs = 2000000; ev = every; moc = 2
    if (reg == "inertia") beta = 1e19
    if (reg == "explicit") { beta = 1e19; integ = "explicit" }
    if (reg == "paper") { beta = 1e12; dt = 1; maxs = 400000; ev = every * 5; moc = 1 }
    extra = ""
    if (reg == "massless" || reg == "massive" || reg == "paperbeta") {
      integ = "quasistatic"; dt = dt * 64 / 5; ev = int(every / 12.8); if (ev < 1) ev = 1
      extra = " -var cgTolerance 1e-6 -var cgMaxIterations 20000"
    }
    if (reg == "massive") beta = 1e19
    if (reg == "massless" || reg == "paperbeta") {
      beta = reg == "paperbeta" ? 1e12 : 1
      extra = extra sprintf(" -var timestepping adaptive -var dtMax %.6g -var dtMin %.6g -var neckChange 0.3 -var neckFloor 0.2 -var displacement 0.01 %s", dt, dt * 1e-8, retry ? "-var maxDisplacement 0.05 -var retry yes" : "-var maxDisplacement 1")
      dt = dt / 4096
    }
    printf "-var dt %.6g -var beta %.6g -var integrator %s -var maxSteps %d -var checkEvery %d -var endDensification %s -var maxOverlapChange %g%s\n", dt, beta, integ, maxs, ev, endDens, moc, extra
  }'
}

# ---------------------------------------------------------------- packings, then sintering runs
declare -A packs
for line in "${plan[@]}"; do IFS='|' read -r fig label key system pargs r t e <<< "$line"; packs[$key]="$system $pargs"; done
jobfile=$(mktemp); trap 'rm -f "$jobfile"' EXIT
for key in "${!packs[@]}"; do echo "pack $key ${packs[$key]}"; done > "$jobfile"
echo "sweep: ${#plan[@]} curves x regimes {$regimes} of ${figures[*]}, $(wc -l < "$jobfile") packings, $jobs jobs at a time, results in $results"
if [[ -n $dry ]]; then cat "$jobfile"; fi
[[ -n $dry ]] || xargs -P "$jobs" -L 1 "$0" --job < "$jobfile"

runname() { echo "${3}_R$(awk -v r="$1" 'BEGIN{printf "%g", r*1e6}')um_T$(awk -v t="$2" 'BEGIN{printf "%g", t-273.15}')C_eta$4"; }
: > "$jobfile"
declare -A seen
IFS=',' read -r -a regime_list <<< "$regimes"
for reg in "${regime_list[@]}"; do
  for line in "${plan[@]}"; do
    IFS='|' read -r fig label key system pargs r t e <<< "$line"
    name=$(runname "$r" "$t" "$key" "$e")
    [[ -n ${seen[$reg/$name]:-} ]] && continue
    seen[$reg/$name]=1
    echo "sinter $reg $name $key -var radius $r -var temperature $t -var eta $e $(regime_args "$reg" "$r" "$t")" >> "$jobfile"
  done
done
todo=0
while read -r _ reg name _; do [[ -s $results/runs/$reg/$name/summary.txt ]] || todo=$((todo + 1)); done < "$jobfile"
echo "sweep: $(wc -l < "$jobfile") sintering runs, $todo to do"
if [[ -n $dry ]]; then cat "$jobfile"; exit 0; fi
start=$(date +%s)
xargs -P "$jobs" -L 1 "$0" --job < "$jobfile"
echo "sweep: sintering finished in $(($(date +%s) - start)) s"

# ---------------------------------------------------------------- post-processing, figure CSVs and plots
post=$(find_post)
[[ -n $post ]] || echo "sweep: sinter-post not found: no variance/theta CSVs (densification.csv per run only)"
while read -r _ reg name _; do
  [[ -s $results/runs/$reg/$name/summary.txt ]] && postprocess_run "$results/runs/$reg/$name"
done < "$jobfile"
lost=$(for f in "$results"/runs/*/*/lost.txt; do [[ $f == *.coarse/lost.txt ]] || cat "$f"; done 2> /dev/null | awk '$1 > 0 { n++; s += $1 } END { printf "%d runs lost %d spheres", n, s }')
echo "sweep: $lost (they left the box; dropped from the measures)"
for fig in $(printf '%s\n' "${figures[@]}" | sed 's/^fig6$/fig5/; s/^fig10$/fig9/' | sort -u); do
  mkdir -p "$results/$fig"
  for reg in "${regime_list[@]}"; do
    out=$results/$fig/$reg.csv curves=()
    echo "label,step,time,n,densification,variance,theta_mean_deg,coordination_mean" > "$out"
    for line in "${plan[@]}"; do
      IFS='|' read -r f label key system pargs r t e <<< "$line"
      [[ $f == "$fig" ]] || continue
      csv=$results/runs/$reg/$(runname "$r" "$t" "$key" "$e")/post.csv
      [[ -s $csv ]] || continue
      awk -v l="$label" 'NR > 1 { print l "," $0 }' "$csv" >> "$out"
      curves+=("$label=$csv")
    done
    ((${#curves[@]})) || continue
    if [[ -x $root/postprocess/plot ]]; then
      "$root/postprocess/plot" -o "$results/$fig/$reg" --title "$fig, regime $reg" "${curves[@]}" > /dev/null \
        || echo "sweep: postprocess/plot failed for $fig $reg"
    else
      "$root/scripts/sweep_plot.sh" "$fig" "$out" "$results/$fig/$reg" "$reg" > /dev/null || echo "sweep: plotting $fig $reg failed"
    fi
    # figures with three packings per curve: also the mean over the packings at equal densification
    # (scripts/packing_mean.py): DIR/FIGURE/REGIME-mean.csv (first column the group), REGIME-mean/*.png,
    # REGIME-mean/GROUP.csv and GROUP_sd.csv (standard deviation over the packings). Runs that lost more
    # than 1 % of their spheres (they left the box) are left out of the mean (listed in REGIME-mean/excluded.txt).
    case $fig in fig11|fig12|fig13) ;; *) continue ;; esac
    declare -A group_files=()
    groups=()
    mkdir -p "$results/$fig/$reg-mean"
    : > "$results/$fig/$reg-mean/excluded.txt"
    for curve in "${curves[@]}"; do
      label=${curve%%=*} group=$(sed -E 's/ ?(seed|packing) [0-9]+//' <<< "${curve%%=*}")
      [[ -n $group ]] || group=packings
      [[ -n ${group_files[$group]:-} ]] || groups+=("$group")
      file=${curve#*=} lostfile=$(dirname "${curve#*=}")/lost.txt
      if [[ -s $lostfile ]] && awk -v l="$(cat "$lostfile")" -F, 'NR == 2 { exit !(l > 0.01 * $3) }' "$file"; then
        echo "$label: lost $(cat "$lostfile") spheres" >> "$results/$fig/$reg-mean/excluded.txt"
        continue
      fi
      group_files[$group]+=" $file"
    done
    meandir=$results/$fig/$reg-mean mean_curves=()
    mkdir -p "$meandir"
    echo "label,step,time,n,densification,variance,theta_mean_deg,coordination_mean" > "$meandir.csv"
    for group in "${groups[@]}"; do
      read -r -a files <<< "${group_files[$group]:-}"
      ((${#files[@]} >= 1)) || continue
      gcsv=$meandir/${group// /_}.csv
      python3 "$root/scripts/packing_mean.py" "$gcsv" "${files[@]}" || { echo "sweep: packing_mean.py failed for $fig $reg $group"; continue; }
      awk -v l="$group (mean of ${#files[@]})" 'NR > 1 { print l "," $0 }' "$gcsv" >> "$meandir.csv"
      mean_curves+=("$group (mean of ${#files[@]})=$gcsv")
    done
    unset group_files
    if ((${#mean_curves[@]})) && [[ -x $root/postprocess/plot ]]; then
      "$root/postprocess/plot" -o "$meandir" --title "$fig, regime $reg, mean over packings" "${mean_curves[@]}" > /dev/null \
        || echo "sweep: postprocess/plot failed for $fig $reg (means)"
    fi
  done
  echo "sweep: $fig -> $(cd "$results/$fig" && ls -d -- * */*.png 2>/dev/null | tr '\n' ' ')"
done
