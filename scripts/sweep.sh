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
#                                   massless one by 11 % at 60000 s (time to 0.34: +8.8 %); the inertial lag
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
#                          were run: the solver refuses a step only when a particle would move 1 radius.
#                          Their runs are named NAME_noretry (the default runs keep their names)
#     --jobs N           LIGGGHTS processes side by side, a whole number >= 1 (default: number of cores)
#     --results DIR      default results/ in the repository (gitignored, shared with other scripts, so taken
#                          as it is); --quick writes to DIR/quick. No
#                          spaces in the path (the case files refuse them). DIR (DIR/quick) must be new, empty,
#                          or an earlier sweep's (marker file DIR/.sweep, or only the entries sweep.sh writes:
#                          packings/ runs/ bin/ figN/ quick/ *.log); anything else is refused, nothing changed.
#                          One sweep at a time per DIR (lock DIR/.lock)
#     --dry-run          list the runs, run and write nothing
#     --retry-failed     rerun the runs marked FAILED (kept as failed otherwise)
#   The sweep runs a private copy of build/bin/liggghts-sinter (DIR/bin, provenance in DIR/bin/provenance.txt),
#   refreshed when the build changed; runs already done are not redone.
#   Every run is skipped when its summary exists (delete the run directory to redo it); failed runs are
#   marked FAILED (with the error) and retried only with --retry-failed. A run is used in the figures and
#   means only when sinter-post read its whole dump (post.csv: one row per frame, up to the run's last step).
#   A rerun clears only the files sweep.sh and LIGGGHTS write in a run or packing directory. The sweep ends
#   with a list of the failed, skipped and unusable runs and packings, and exit status 1 if there are any
#   (2: bad arguments or results directory, 130/143: interrupted; the running jobs are stopped too).
#
# Layout: DIR/packings/KEY/pack.restart (+ .txt summary), DIR/runs/REGIME/NAME/{sinter.dump,vtk/,
# densification.csv,summary.txt,post.csv}, DIR/FIGURE/REGIME.csv (all curves of the figure, first column
# the curve label) and DIR/FIGURE/REGIME/*.png (postprocess/plot; scripts/sweep_plot.sh if it is missing).
# Needs build/bin/liggghts-sinter; sinter-post from build/bin or /work/build-post/bin (or $SINTER_POST);
# PNGs with gnuplot.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
liggghts=${LIGGGHTS_SINTER:-$root/build/bin/liggghts-sinter}

die() { echo "sweep.sh: $*" >&2; exit 2; }
known_regimes=(massless massive paperbeta qs inertia explicit paper)

find_post() {
  local p
  for p in "${SINTER_POST:-}" "$root/build/bin/sinter-post" /work/build-post/bin/sinter-post; do
    [[ -n $p && -x $p ]] && { echo "$p"; return; }
  done
  command -v sinter-post || true
}

# Entries that sweep.sh and LIGGGHTS write in a packing / run directory: the only ones a rerun removes.
pack_outputs=(pack.restart pack.restart.txt pack.restart.txt.check log.liggghts screen.txt FAILED)
run_outputs=(densification.csv dt.csv log.liggghts screen.txt sinter.dump summary.txt vtk post.csv post.csv.part
  post.csv.part.tmp post.csv.tmp post.err lost.txt FAILED refined)
clear_outputs() { # DIR NAME...: removes those entries of DIR, keeps (and names) any other
  local dir=$1 e kept; shift
  mkdir -p "$dir"
  for e in "$@"; do rm -rf -- "${dir:?}/$e"; done
  kept=$(cd "$dir" && ls -A)
  [[ -z $kept ]] || echo "note     kept in $dir what sweep.sh did not write there: $(echo "$kept" | paste -sd' ')"
}

# The frames of a dump (consecutive repeats of a step count once, as sinter-post skips them).
dump_frames() { awk 'p { if (!n || $1 != last) n++; last = $1; p = 0; next } /^ITEM: TIMESTEP/ { p = 1 } END { print n + 0 }' "$1"; }

# sinter-post on one run directory, unless its post.csv is complete: one row per dumped frame, the last at the
# run's last step. With --intersect: spheres lost by the run (leaving the box) are dropped from the measures;
# their number is written to DIR/lost.txt. Status 0: post.csv complete; 1: failed (post_msg says why; no
# post.csv is left then); 2: sinter-post not found.
post_msg=""
# true when the sinter-post CSV FILE has one row per frame (FRAMES), the last at step STEPS; rows and last set
csv_complete() { # FILE FRAMES STEPS
  rows=$(($(wc -l < "$1") - 1)) last=$(tail -1 "$1" | cut -d, -f1)
  [[ $rows == "$2" && $last == "$3" ]]
}
postprocess_run() {
  local dir=$1 post dt frames rows last steps rc
  post_msg=""
  [[ -s $dir/sinter.dump ]] || { rm -f "$dir/post.csv" "$dir/lost.txt"; post_msg="no sinter.dump"; return 1; }
  frames=$(dump_frames "$dir/sinter.dump")
  steps=$(tr ' ' '\n' < "$dir/summary.txt" | sed -n 's/^steps=//p')
  if [[ -s $dir/post.csv ]] && csv_complete "$dir/post.csv" "$frames" "$steps"; then
    [[ -s $dir/lost.txt ]] || awk -F, 'NR == 2 { n0 = $3 } END { print n0 - $3 }' "$dir/post.csv" > "$dir/lost.txt"
    return 0
  fi
  post=$(find_post)
  [[ -n $post ]] || { post_msg="not post-processed (sinter-post not found)"; return 2; }
  rm -f "$dir/post.csv" "$dir/post.csv.part" "$dir/lost.txt"
  dt=$(sed -n 's/.* dt=\([^ ]*\) .*/\1/p' "$dir/summary.txt")
  [[ -n $dt ]] || { post_msg="summary.txt has no dt="; return 1; }
  rc=0
  "$post" --intersect --csv "$dir/post.csv.part" --dt "$dt" "$dir/sinter.dump" 2> "$dir/post.err" || rc=$?
  if ((rc)); then
    rm -f "$dir/post.csv.part"
    post_msg="sinter-post failed (exit status $rc): $(grep -v '^ *$' "$dir/post.err" | tail -1 | head -c 200) (see $dir/post.err; delete the run directory to redo the run)"
    return 1
  fi
  if ! csv_complete "$dir/post.csv.part" "$frames" "$steps"; then
    rm -f "$dir/post.csv.part"
    post_msg="sinter-post wrote $rows rows (last step $last) for the $frames frames of sinter.dump (run to step $steps)"
    return 1
  fi
  # the time column from the run's own log (densification.csv, written at the dumped steps): with an
  # adaptive time step (massless regime) step x dt is not the simulated time
  if [[ -s $dir/densification.csv ]] && ! "$root/scripts/logged_times.sh" "$dir/densification.csv" "$dir/post.csv.part"; then
    rm -f "$dir/post.csv.part" "$dir/post.csv.part.tmp"
    post_msg="scripts/logged_times.sh failed on $dir/post.csv"; return 1
  fi
  mv "$dir/post.csv.part" "$dir/post.csv"
  awk -F, 'NR == 2 { n0 = $3 } END { print n0 - $3 }' "$dir/post.csv" > "$dir/lost.txt"
}

# true when a massless run lost more than 1 % of its spheres (lost.txt against atoms_start of summary.txt)
lost_many() {
  [[ -s $1/lost.txt && -s $1/summary.txt ]] &&
    awk -v l="$(cat "$1/lost.txt")" '{ for (k = 1; k <= NF; k++) if ($k ~ /^atoms_start=/) n = substr($k, 13) }
      END { exit !(l > 0.01 * n) }' "$1/summary.txt"
}
# true when the done run DIR of REGIME is to be redone: a massless run, not a redo itself, that lost too many
needs_redo() { [[ $2 == massless && ! -e $1.coarse && ! -e $1/refined ]] && lost_many "$1"; }

# The reason of a failed LIGGGHTS run (status STATUS, OUTPUT missing) into DIR/FAILED: the first ERROR and
# LINES-1 lines after it, else the last LINES lines of screen.txt, else a line saying there was no output.
record_failure() { # DIR STATUS OUTPUT LINES
  { grep -a -m1 -A$(($4 - 1)) ERROR "$1/screen.txt" || tail -"$4" "$1/screen.txt"; } > "$1/FAILED" 2> /dev/null || true
  [[ -s $1/FAILED ]] || echo "LIGGGHTS exited with status $2 without $3 and without output" > "$1/FAILED"
}

# ---------------------------------------------------------------- one job (called through xargs)
# job pack KEY SYSTEM ARGS...   |   job sinter REGIME NAME PACKKEY ARGS...
if [[ ${1:-} == --job ]]; then
  [[ -n ${SWEEP_RESULTS:-} ]] || die "--job is internal (the jobs that sweep.sh starts itself); run sweep.sh FIGURE... (see --help)"
  shift
  kind=$1; shift
  results=$SWEEP_RESULTS
  if [[ $kind == pack ]]; then
    key=$1 system=$2; shift 2
    dir=$results/packings/$key
    [[ -s $dir/pack.restart.txt ]] && exit 0
    clear_outputs "$dir" "${pack_outputs[@]}"
    start=$(date +%s)
    if stdbuf -oL "$liggghts" -in "$root/cases/$system/in.$system" -var cases "$root/cases" -var stage pack \
        -var out "$dir" -var packfile "$dir/pack.restart" "$@" -log "$dir/log.liggghts" > "$dir/screen.txt" 2>&1 &&
        [[ -s $dir/pack.restart.txt ]]; then
      echo "packed   $key ($(($(date +%s) - start)) s): $(cat "$dir/pack.restart.txt")"
    else
      record_failure "$dir" $? pack.restart.txt 1
      echo "FAILED   packing $key: $(head -c 300 "$dir/FAILED")"
    fi
    exit 0
  fi
  regime=$1 name=$2 packkey=$3; shift 3
  dir=$results/runs/$regime/$name
  # A massless run that lost more than 1 % of its spheres (a fast event moved spheres far in one step before
  # the displacement bound, which acts on the next step, cut it; they drift out of the box) is redone once, at
  # once, with a 5x tighter bound (displacement 0.002); the first attempt is kept as NAME.coarse, the redone
  # run has a file 'refined'. A NAME.coarse marks NAME as the redo (also when the redo was interrupted).
  refine_args() { # ARGS...: displacement set to 0.002
    local a prev=""; args=()
    for a in "$@"; do [[ $prev == displacement ]] && a=0.002; args+=("$a"); prev=$a; done
  }
  start_redo() {
    mv "$dir" "$dir.coarse"
    echo "REDO     $regime/$name with displacement 0.002 (lost $(cat "$dir.coarse/lost.txt") of $(tr ' ' '\n' < "$dir.coarse/summary.txt" | sed -n 's/^atoms_start=//p') spheres; first attempt kept as $name.coarse)"
  }
  if [[ -s $dir/summary.txt ]]; then
    # done; a run of an earlier sweep that lost too many spheres is redone now
    needs_redo "$dir" "$regime" || exit 0
    start_redo
  fi
  redo=""
  if [[ $regime == massless && -s $dir.coarse/summary.txt ]]; then redo=1; refine_args "$@"; set -- "${args[@]}"; fi
  [[ -e $dir/FAILED && -z ${SWEEP_RETRY:-} ]] && exit 0
  pack=$results/packings/$packkey/pack.restart
  [[ -s $pack.txt ]] || { echo "SKIPPED  $regime/$name: no packing $packkey"; exit 0; }
  while :; do
    clear_outputs "$dir" "${run_outputs[@]}"
    [[ -z $redo ]] || echo "redone with displacement 0.002: the first attempt (displacement 0.01, kept in $name.coarse) lost $(cat "$dir.coarse/lost.txt" 2> /dev/null || echo '?') spheres" > "$dir/refined"
    start=$(date +%s)
    if stdbuf -oL "$liggghts" -in "$root/cases/sinter/in.sinter" -var cases "$root/cases" -var packfile "$pack" \
        -var out "$dir" "$@" -log "$dir/log.liggghts" > "$dir/screen.txt" 2>&1 && [[ -s $dir/summary.txt ]]; then
      rc=0; postprocess_run "$dir" || rc=$?
      done_count=$(find "$results/runs" -name '*.coarse' -prune -o -name summary.txt -print | wc -l)
      echo "done     $regime/$name ($(($(date +%s) - start)) s, $done_count runs done): $(cut -d' ' -f1-3 "$dir/summary.txt")"
      ((rc != 1)) || echo "FAILED   $regime/$name: post-processing: $post_msg"
      if [[ $regime == massless && -z $redo ]] && lost_many "$dir"; then
        start_redo; redo=1; refine_args "$@"; set -- "${args[@]}"; continue
      fi
    else
      record_failure "$dir" $? summary.txt 3
      echo "FAILED   $regime/$name ($(($(date +%s) - start)) s): $(head -c 300 "$dir/FAILED")"
    fi
    break
  done
  exit 0
fi

# ---------------------------------------------------------------- options
quick="" regimes=massless,massive jobs=$(nproc) results=$root/results results_given="" dry="" retry=1 figures=()
value() { # OPTION ARGS-LEFT...: the option's value, which must be there
  (($# >= 2)) && [[ $2 != --* ]] || die "$1 needs a value ($1 $(case $1 in --regimes) echo LIST ;; --jobs) echo N ;; *) echo DIR ;; esac)); see --help"
}
while (($#)); do
  case $1 in
    --quick) quick=1 ;;
    --regimes) value "$@"; regimes=$2; shift ;;
    --jobs) value "$@"; jobs=$2; shift
      [[ $jobs =~ ^[1-9][0-9]*$ ]] || die "--jobs '$jobs': the number of LIGGGHTS processes side by side must be a whole number >= 1" ;;
    --results) value "$@"; results=$2 results_given=1; shift ;;
    --dry-run) dry=1 ;;
    --no-retry) retry="" ;;
    --retry-failed) export SWEEP_RETRY=1 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    fig3|fig4|fig5|fig7|fig8|fig9|fig11|fig12|fig13) figures+=("$1") ;;
    fig6) figures+=(fig5) ;;   # (Figs. 5-6 come from the same runs, as Figs. 9-10)
    fig10) figures+=(fig9) ;;
    all) figures+=(fig3 fig4 fig5 fig7 fig8 fig9 fig11 fig12 fig13) ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
  shift
done
((${#figures[@]})) || die "name a figure (fig3 ... fig13) or all; see --help"
# each figure once (a figure named twice would double its curves and falsify its means)
mapfile -t figures < <(printf '%s\n' "${figures[@]}" | awk '!seen[$0]++')
regime_list=() accepted=$(printf '%s, ' "${known_regimes[@]}"); accepted=${accepted%, }
IFS=',' read -r -a given <<< "$regimes,"   # (the trailing comma: an empty last name is seen too)
((${#given[@]})) || die "--regimes '$regimes': no regime named (accepted: $accepted)"
for reg in "${given[@]}"; do
  [[ -n $reg ]] || die "--regimes '$regimes': an empty regime name (accepted: $accepted; comma-separated)"
  [[ " ${known_regimes[*]} " == *" $reg "* ]] || die "--regimes '$regimes': unknown regime '$reg' (accepted: $accepted)"
  [[ " ${regime_list[*]} " == *" $reg "* ]] || regime_list+=("$reg")
done
[[ $regimes != *, ]] || die "--regimes '$regimes': an empty regime name (accepted: $accepted; comma-separated)"
regimes=$(IFS=,; echo "${regime_list[*]}")
[[ -n $results ]] || die "--results '': an empty directory name; give a directory (--results DIR)"
[[ ! $results =~ [[:space:]] ]] || die "--results '$results': a path with spaces or other white space (the case files refuse them); choose another directory"
[[ -x $liggghts ]] || { echo "sweep.sh: $liggghts not built (cmake --build build)" >&2; exit 1; }
[[ -n $quick ]] && results=${results%/}/quick
[[ ! -e $results || -d $results ]] || die "--results: $results exists and is not a directory; choose another --results"

# The results directory: sweep.sh's own (marker DIR/.sweep), new or empty, or an earlier sweep's without the
# marker (only the entries sweep.sh writes), or the repository's results/ (shared with other scripts).
marker_header="# written by scripts/sweep.sh: this directory holds its results (packings/, runs/, bin/, figN/); see sweep.sh --help"
legacy_entry() {
  case $1 in
    packings | runs | bin | quick | fig3 | fig4 | fig5 | fig7 | fig8 | fig9 | fig11 | fig12 | fig13 | *.log | .lock | .sweep) return 0 ;;
  esac
  return 1
}
if [[ -d $results && ! ( -f $results/.sweep && $(head -1 "$results/.sweep") == "$marker_header" ) ]]; then
  if [[ -z $results_given && $results -ef $root/results ]]; then :
  else
    mapfile -t foreign < <(cd "$results" && ls -A | while IFS= read -r e; do legacy_entry "$e" || echo "$e"; done)
    ((${#foreign[@]} == 0)) || die "--results $results: the directory is not empty and was not written by sweep.sh" \
      "(no marker $results/.sweep; entries ${foreign[*]:0:5}$( ((${#foreign[@]} <= 5)) || echo " ...")); nothing was changed." \
      "Choose a new or empty --results, or move them elsewhere"
  fi
fi

if [[ -z $dry ]]; then
  mkdir -p "$results/bin"
  results=$(cd "$results" && pwd)
  # one sweep at a time in a results directory (the jobs inherit the lock)
  exec 9>> "$results/.lock"
  flock -n 9 || die "--results $results: in use by another sweep.sh (pid $(cat "$results/.lock" 2> /dev/null || echo ?)); wait for it to end"
  echo $$ > "$results/.lock"
  [[ -f $results/.sweep ]] || echo "$marker_header" > "$results/.sweep"
  # a private copy of the executable, so that a rebuild during the sweep neither breaks nor mixes its runs
  if ! cmp -s "$liggghts" "$results/bin/liggghts-sinter"; then
    cp "$liggghts" "$results/bin/liggghts-sinter.new" && mv "$results/bin/liggghts-sinter.new" "$results/bin/liggghts-sinter"
    echo "$(date -u +%FT%TZ) copied $liggghts ($(sha256sum < "$liggghts" | cut -c1-16), repository at $(git -C "$root" rev-parse --short HEAD 2> /dev/null))" >> "$results/bin/provenance.txt"
  fi
  export LIGGGHTS_SINTER=$results/bin/liggghts-sinter
fi
export SWEEP_RESULTS=$results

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
    fig5) for e in 0.001 0.01 0.05 0.1 0.4 0.8 2; do add fig5 "eta $e" "$(s1key 10007)" system1 "$(s1args 10007)" 22e-6 1323.15 $e; done ;;
    fig7) for e in 0 0.001 0.01 0.1 0.2; do add fig7 "eta $e" "$(s1key 10007)" system1 "$(s1args 10007)" 50e-6 1323.15 $e; done ;;
    fig8) for e in 0.01 0.1 0.2 2; do add fig8 "eta $e" "$(s1key 10007)" system1 "$(s1args 10007)" 22e-6 1323.15 $e; done ;;
    fig9) for t in 850 950 1050; do add fig9 "T ${t} C" "$(s1key 10007)" system1 "$(s1args 10007)" 22e-6 $(awk -v t=$t 'BEGIN{print t+273.15}') 0.001; done ;;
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
jobfile=$(mktemp); trap 'rm -f "$jobfile"' EXIT
# Jobs through xargs in their own process group: SIGINT/SIGTERM to sweep.sh stop them too.
xpid=""
stop() {
  trap - INT TERM
  if [[ -n $xpid ]]; then
    echo "sweep.sh: $1: stopping the running jobs (xargs $xpid and its LIGGGHTS processes)" >&2
    kill -TERM -- "-$xpid" 2> /dev/null || true
    wait "$xpid" 2> /dev/null || true
  fi
  echo "sweep.sh: interrupted ($1); rerun the same command to resume (finished runs are kept)" >&2
  exit "$2"
}
trap 'stop SIGINT 130' INT
trap 'stop SIGTERM 143' TERM
run_jobs() {
  set -m
  xargs -P "$jobs" -L 1 "$0" --job < "$jobfile" &
  xpid=$!
  set +m
  wait "$xpid" || true
  xpid=""
}

declare -A packs
pack_order=()
for line in "${plan[@]}"; do
  IFS='|' read -r fig label key system pargs r t e <<< "$line"
  [[ -n ${packs[$key]:-} ]] || pack_order+=("$key")
  packs[$key]="$system $pargs"
done
ptodo=0
for key in "${pack_order[@]}"; do
  echo "pack $key ${packs[$key]}"
  [[ -s $results/packings/$key/pack.restart.txt ]] || ptodo=$((ptodo + 1))
done > "$jobfile"
echo "sweep: ${#plan[@]} curves x regimes {$regimes} of ${figures[*]}, ${#pack_order[@]} packings ($ptodo to do), $jobs jobs at a time, results in $results"
if [[ -n $dry ]]; then cat "$jobfile"; else run_jobs; fi

# --no-retry runs differ from the default ones in the regimes that retry steps: their own names
runname() { # R T PACKKEY ETA REGIME
  local n
  n="${3}_R$(awk -v r="$1" 'BEGIN{printf "%g", r*1e6}')um_T$(awk -v t="$2" 'BEGIN{printf "%g", t-273.15}')C_eta$4"
  [[ -n $retry || ( $5 != massless && $5 != paperbeta ) ]] || n=${n}_noretry
  echo "$n"
}
: > "$jobfile"
declare -A seen
runs=() todo=0 failed_before=0 redos=0 done_before=0
for reg in "${regime_list[@]}"; do
  for line in "${plan[@]}"; do
    IFS='|' read -r fig label key system pargs r t e <<< "$line"
    name=$(runname "$r" "$t" "$key" "$e" "$reg")
    [[ -n ${seen[$reg/$name]:-} ]] && continue
    seen[$reg/$name]=1 runs+=("$reg/$name")
    echo "sinter $reg $name $key -var radius $r -var temperature $t -var eta $e $(regime_args "$reg" "$r" "$t")" >> "$jobfile"
    d=$results/runs/$reg/$name
    if [[ -s $d/summary.txt ]]; then
      if needs_redo "$d" "$reg"; then redos=$((redos + 1)); todo=$((todo + 1))
      else done_before=$((done_before + 1)); fi
    elif [[ -e $d/FAILED && -z ${SWEEP_RETRY:-} ]]; then failed_before=$((failed_before + 1))
    else todo=$((todo + 1)); fi
  done
done
echo "sweep: ${#runs[@]} sintering runs: $done_before done, $todo to do$( ((redos == 0)) || echo " ($redos to redo with displacement 0.002)")$( ((failed_before == 0)) || echo ", $failed_before failed earlier (kept; --retry-failed reruns them)")"
if [[ -n $dry ]]; then cat "$jobfile"; exit 0; fi
start=$(date +%s)
run_jobs
echo "sweep: sintering finished in $(($(date +%s) - start)) s"

# ---------------------------------------------------------------- post-processing, figure CSVs and plots
post=$(find_post)
[[ -n $post ]] || echo "sweep: sinter-post not found: no variance/theta CSVs (densification.csv per run only)"
# the state of every run: usable[RUN] (post.csv complete) or problem[RUN] (why not)
declare -A usable problem
for run in "${runs[@]}"; do
  d=$results/runs/$run
  if [[ -s $d/summary.txt ]]; then
    rc=0; postprocess_run "$d" || rc=$?
    if ((rc == 0)); then usable[$run]=1; else problem[$run]=$post_msg; fi
  elif [[ -e $d/FAILED ]]; then
    problem[$run]="failed: $(head -1 "$d/FAILED" | head -c 200)$( [[ -n ${SWEEP_RETRY:-} ]] || echo " (--retry-failed reruns it)")"
  else
    key=$(grep -m1 "^sinter ${run%%/*} ${run#*/} " "$jobfile" | cut -d' ' -f4)
    if [[ ! -s $results/packings/$key/pack.restart.txt ]]; then problem[$run]="skipped: no packing $key"
    else problem[$run]="not done (see the log above)"; fi
  fi
done
shopt -s nullglob
lost=$(for f in "$results"/runs/*/*/lost.txt; do [[ $f == *.coarse/lost.txt ]] || cat "$f"; done | awk '$1 > 0 { n++; s += $1 } END { printf "%d runs lost %d spheres", n, s }')
shopt -u nullglob
echo "sweep: $lost (they left the box; dropped from the measures)"
header="label,step,time,n,densification,variance,theta_mean_deg,coordination_mean"
for fig in "${figures[@]}"; do
  mkdir -p "$results/$fig"
  for reg in "${regime_list[@]}"; do
    out=$results/$fig/$reg.csv curves=() left=()
    { echo "$header"
      for line in "${plan[@]}"; do
        IFS='|' read -r f label key system pargs r t e <<< "$line"
        [[ $f == "$fig" ]] || continue
        run=$reg/$(runname "$r" "$t" "$key" "$e" "$reg")
        if [[ -z ${usable[$run]:-} ]]; then left+=("$label: ${problem[$run]:-not done}"); continue; fi
        csv=$results/runs/$run/post.csv
        awk -v l="$label" 'NR > 1 { print l "," $0 }' "$csv"
        curves+=("$label=$csv")
      done; } > "$out.tmp"
    # (the loop ran in this shell: curves and left are set; the CSV is replaced only when complete)
    mv "$out.tmp" "$out"
    for l in "${left[@]}"; do echo "sweep: $fig $reg: left out $l"; done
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
    # than 1 % of their spheres (they left the box), and failed or unusable runs, are left out of the mean
    # (listed in REGIME-mean/excluded.txt; the label says "mean of N of M").
    case $fig in fig11|fig12|fig13) ;; *) continue ;; esac
    declare -A group_files=() group_total=()
    groups=()
    meandir=$results/$fig/$reg-mean mean_curves=()
    mkdir -p "$meandir"
    : > "$meandir/excluded.txt.tmp"
    for line in "${plan[@]}"; do
      IFS='|' read -r f label key system pargs r t e <<< "$line"
      [[ $f == "$fig" ]] || continue
      group=$(sed -E 's/ ?(seed|packing) [0-9]+//' <<< "$label")
      [[ -n $group ]] || group=packings
      [[ -n ${group_total[$group]:-} ]] || groups+=("$group")
      group_total[$group]=$((${group_total[$group]:-0} + 1))
      run=$reg/$(runname "$r" "$t" "$key" "$e" "$reg")
      if [[ -z ${usable[$run]:-} ]]; then echo "$label: ${problem[$run]:-not done}" >> "$meandir/excluded.txt.tmp"; continue; fi
      file=$results/runs/$run/post.csv lostfile=$results/runs/$run/lost.txt
      if [[ -s $lostfile ]] && awk -v l="$(cat "$lostfile")" -F, 'NR == 2 { exit !(l > 0.01 * $3) }' "$file"; then
        echo "$label: lost $(cat "$lostfile") spheres" >> "$meandir/excluded.txt.tmp"
        continue
      fi
      group_files[$group]+=" $file"
    done
    mv "$meandir/excluded.txt.tmp" "$meandir/excluded.txt"
    echo "$header" > "$meandir.csv.tmp"
    for group in "${groups[@]}"; do
      read -r -a files <<< "${group_files[$group]:-}"
      ((${#files[@]} >= 1)) || continue
      gcsv=$meandir/${group// /_}.csv
      python3 "$root/scripts/packing_mean.py" "$gcsv" "${files[@]}" || { echo "sweep: packing_mean.py failed for $fig $reg $group"; continue; }
      glabel="$group (mean of ${#files[@]})"
      ((${#files[@]} == ${group_total[$group]})) || glabel="$group (mean of ${#files[@]} of ${group_total[$group]})"
      awk -v l="$glabel" 'NR > 1 { print l "," $0 }' "$gcsv" >> "$meandir.csv.tmp"
      mean_curves+=("$glabel=$gcsv")
    done
    mv "$meandir.csv.tmp" "$meandir.csv"
    unset group_files group_total
    if ((${#mean_curves[@]})) && [[ -x $root/postprocess/plot ]]; then
      "$root/postprocess/plot" -o "$meandir" --title "$fig, regime $reg, mean over packings" "${mean_curves[@]}" > /dev/null \
        || echo "sweep: postprocess/plot failed for $fig $reg (means)"
    fi
    [[ ! -s $meandir/excluded.txt ]] || echo "sweep: $fig $reg: left out of the means: $(paste -sd';' "$meandir/excluded.txt")"
  done
  echo "sweep: $fig -> $(cd "$results/$fig" && ls -d -- * */*.png 2>/dev/null | tr '\n' ' ')"
done

# ---------------------------------------------------------------- summary
bad_packs=()
for key in "${pack_order[@]}"; do
  d=$results/packings/$key
  [[ -s $d/pack.restart.txt ]] || bad_packs+=("packing $key: failed: $(head -1 "$d/FAILED" 2> /dev/null | head -c 200 || true)")
done
bad_runs=()
for run in "${runs[@]}"; do [[ -n ${usable[$run]:-} ]] || bad_runs+=("$run: ${problem[$run]:-not done}"); done
if ((${#bad_packs[@]} + ${#bad_runs[@]} == 0)); then
  echo "sweep: all ${#pack_order[@]} packings and ${#runs[@]} runs done and post-processed"
  exit 0
fi
echo "sweep: NOT COMPLETE: ${#bad_packs[@]} of ${#pack_order[@]} packings and ${#bad_runs[@]} of ${#runs[@]} runs failed, skipped or unusable (left out of the figures and means):"
printf '  %s\n' "${bad_packs[@]}" "${bad_runs[@]}"
echo "sweep.sh: ${#bad_runs[@]} runs and ${#bad_packs[@]} packings not usable (listed above)" >&2
exit 1
