#!/usr/bin/env bash
# One representative case end to end: System 1 of Wang & Chen (2012) (1185 equal copper spheres of 22 um,
# cube of edge 20 R, 62 %), packed, then sintered freely at 1050 C with eta = 0.001 in the massless limit
# (fix sinter/implicit with real masses, beta = 1, and fix sinter/adapt: the sweeps' massless regime,
# docs/results.md) until (D - D0)/D0 = 0.34; then sinter-post (CSV and VTK), PNG plots (postprocess/plot)
# and, if ParaView is installed (scripts/install-paraview.sh), pictures of the first and last frames
# (postprocess/render). About a minute on one core.
#
#   scripts/run_case.sh [--quick] [--out DIR] [-var NAME VALUE ...]
#     --quick     150 spheres, to densification 0.10 (seconds)
#     --out DIR   default results/case (results/case_quick with --quick). DIR must be new, empty, or the
#                 output of an earlier run_case.sh (listed in its file DIR/.run_case), which is then
#                 cleared; a directory holding anything else is refused and left as it is
#     -var ...    passed to LIGGGHTS (cases/system1/in.system1), e.g. -var eta 0.1; they take precedence over
#                 --quick and the massless settings below (at another radius or temperature also scale dtMax
#                 like tau ~ R^4 / Delta_b(T), as scripts/sweep.sh does). Not accepted: out (use --out),
#                 cases, and stage other than all (for stage pack or sinter run liggghts-sinter directly)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
liggghts=${LIGGGHTS_SINTER:-$root/build/bin/liggghts-sinter}
die() { echo "run_case.sh: $*" >&2; exit 2; }
is_option() { [[ $1 == --quick || $1 == --out || $1 == -var || $1 == -h || $1 == --help ]]; }
# the -var values that select an include file (cases/include/PREFIX_VALUE.in): refused here, before the
# packing, rather than by LIGGGHTS after it
choice_prefix() {
  case $1 in
    integrator) echo integrator ;; timestepping) echo sinter_timestep ;;
    packModel) echo packmodel ;; distribution) echo distribution ;; *) return 1 ;;
  esac
}
check_var() {
  local name=$1 value=$2 prefix accepted
  [[ $name =~ ^[A-Za-z_][A-Za-z0-9_]*$ ]] || die "-var '$name': not a variable name (letters, digits, _)"
  [[ -n $value ]] || die "-var $name: empty value"
  ! is_option "$value" || die "-var needs NAME VALUE (-var $name is followed by the option '$value')"
  case $name in
    out) die "-var out $value: the output directory is set with --out DIR (run_case.sh passes -var out itself)" ;;
    cases) die "-var cases $value: run_case.sh runs the case files of this repository ($root/cases)" ;;
    stage) [[ $value == all ]] || die "-var stage $value: run_case.sh runs stage all only (packing, sintering," \
      "post-processing); for stage pack or sinter run liggghts-sinter -in cases/system1/in.system1 directly" ;;
  esac
  if prefix=$(choice_prefix "$name") && [[ ! -f $root/cases/include/${prefix}_$value.in ]]; then
    accepted=$(cd "$root/cases/include" && ls "${prefix}"_*.in | sed "s/^${prefix}_//; s/\.in$//" | paste -sd' ')
    die "-var $name $value: accepted values are $accepted"
  fi
}

quick="" out="" vars=()
while (($#)); do
  case $1 in
    --quick) quick=1 ;;
    --out)
      if (($# < 2)) || [[ -z $2 ]] || is_option "$2"; then die "--out needs a directory (--out DIR)"; fi
      out=$2; shift ;;
    -var)
      (($# >= 3)) || die "-var needs NAME VALUE"
      check_var "$2" "$3"; vars+=(-var "$2" "$3"); shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
  shift
done
[[ -x $liggghts ]] || { echo "run_case.sh: $liggghts not built (cmake --build build)" >&2; exit 1; }
# The first -var of a name wins in LIGGGHTS: the user's come first, then --quick's and the massless regime's
# of scripts/sweep.sh at 22 um / 1050 C.
if [[ -n $quick ]]; then
  vars+=(-var natoms 150 -var endDensification 0.10)
  default_out=$root/results/case_quick
else
  default_out=$root/results/case
fi
out=${out:-$default_out}
vars+=(-var integrator quasistatic -var beta 1 -var cgTolerance 1e-6 -var cgMaxIterations 20000
  -var timestepping adaptive -var dt 0.015625 -var dtMax 64 -var dtMin 6.4e-07 -var neckChange 0.3
  -var neckFloor 0.2 -var displacement 0.01 -var maxDisplacement 1 -var checkEvery 31)

# The output directory: only what run_case.sh wrote there is ever deleted. DIR/.run_case (first line the
# header below) lists its entries as they were when the last run ended; anything else in DIR refuses the run.
marker_header="# written by scripts/run_case.sh: its outputs in this directory (cleared by its next run here)"
# results/case and results/case_quick of a run_case.sh from before the marker: only its output names
legacy_output() {
  case $1 in
    densification.csv | dt.csv | log.liggghts | pack.restart | pack.restart.txt | plots | post.csv | post.csv.tmp | \
      post.err | post_vtk | render.log | screen.txt | sinter.dump | summary.txt | vtk | sinter_*.png | case.csv | \
      case_*_vs_*.png) return 0 ;;
  esac
  return 1
}
if [[ -e $out && ! -d $out ]]; then
  die "--out $out: exists and is not a directory; choose another --out"
elif [[ -d $out ]]; then
  mapfile -t present < <(cd "$out" && ls -A)
  if ((${#present[@]})); then
    marker=$out/.run_case foreign=()
    declare -A owned=()
    if [[ -f $marker && $(head -1 "$marker") == "$marker_header" ]]; then
      while IFS= read -r e; do owned[x$e]=1; done < <(tail -n +2 "$marker")
      for e in "${present[@]}"; do
        [[ $e == .run_case || $e == .run_case.new || -n ${owned[x$e]:-} ]] || foreign+=("$e")
      done
    elif [[ $out -ef $default_out ]]; then
      for e in "${present[@]}"; do legacy_output "$e" || foreign+=("$e"); done
    else
      die "--out $out: the directory is not empty and was not written by run_case.sh (no marker $marker);" \
        "nothing was changed. Choose a new or empty --out, or remove the directory yourself"
    fi
    ((${#foreign[@]} == 0)) || die "--out $out: holds entries that run_case.sh did not write" \
      "(${foreign[*]:0:5}$( ((${#foreign[@]} <= 5)) || echo " ...")); nothing was changed." \
      "Move them elsewhere, or choose another --out"
    # (only the entries present, all of them run_case.sh's: never a name read from the marker)
    echo "run_case: clearing the outputs of an earlier run_case.sh in $out"
    for e in "${present[@]}"; do rm -rf -- "${out:?}/$e"; done
  fi
fi
mkdir -p "$out"
out=$(cd "$out" && pwd)
echo "$marker_header" > "$out/.run_case"
# (Listed when the script ends, however it ends, so that the next run may clear them.)
trap '{ echo "$marker_header"; cd "$out" && ls -A | grep -vxF -e .run_case -e .run_case.new; } > "$out/.run_case.new" || true
  mv -f "$out/.run_case.new" "$out/.run_case"' EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

echo "run_case: packing and sintering (System 1) -> $out  [log: $out/log.liggghts]"
start=$(date +%s)
stdbuf -oL "$liggghts" -in "$root/cases/system1/in.system1" -var cases "$root/cases" -var out "$out" \
  "${vars[@]}" -log "$out/log.liggghts" > "$out/screen.txt" 2>&1 || {
  rc=$?
  # LIGGGHTS' ERROR lines may be missing from screen.txt (stdout redirected to a file): the log has them too
  grep -a -h -B1 -A3 ERROR "$out/screen.txt" || grep -a -h -A3 ERROR "$out/log.liggghts" 2> /dev/null ||
    tail -20 "$out/screen.txt"
  echo "run_case.sh: LIGGGHTS failed (exit status $rc); log $out/log.liggghts, screen output $out/screen.txt" >&2
  exit 1
}
grep -a -E '^(packing|sintering):' "$out/screen.txt" | sed 's/^/  /' || true
echo "run_case: LIGGGHTS took $(($(date +%s) - start)) s"
dt=$(sed -n 's/.* dt=\([^ ]*\) .*/\1/p' "$out/summary.txt" 2> /dev/null || true)
[[ -n $dt && -s $out/sinter.dump && -s $out/densification.csv ]] || {
  echo "run_case.sh: LIGGGHTS ended without its sintering outputs (summary.txt with dt=, sinter.dump," \
    "densification.csv) in $out; see $out/log.liggghts" >&2; exit 1; }

post=""
for p in "${SINTER_POST:-}" "$root/build/bin/sinter-post" /work/build-post/bin/sinter-post; do
  [[ -n $p && -x $p ]] && { post=$p; break; }
done
[[ -n $post ]] || post=$(command -v sinter-post || true)
if [[ -z $post ]]; then
  echo "run_case: sinter-post not built: outputs are $out/densification.csv, sinter.dump and vtk/"; exit 0
fi
"$post" --csv "$out/post.csv" --dt "$dt" --vtk "$out/post_vtk" "$out/sinter.dump" 2> "$out/post.err" || {
  rc=$?; tail -5 "$out/post.err" >&2
  echo "run_case.sh: sinter-post failed (exit status $rc); messages in $out/post.err" >&2; exit 1; }
# The simulated time of every frame (sinter-post's step x dt is not it with an adaptive step), for
# logged_times.sh: the times logged every checkEvery steps (densification.csv), and between them (frames
# when dumpEvery is not a multiple of checkEvery) interpolated in the summed steps of dt.csv (step n, then
# the dt of step n+1; exact unless a retry halved a step there), or in the step count without dt.csv.
frame_times=$out/frame_times.csv
dtlog=$out/dt.csv; [[ -s $dtlog ]] || dtlog=/dev/null
awk -F, -v dt0="$dt" '
  FNR == 1 { next }
  f == 1 { w[$1 + 1] = $2; next }                          # dt.csv: w[s] = dt of step s (s >= 2)
  f == 2 { n++; ls[n] = $1; lt[n] = $2; next }            # densification.csv: logged steps and times
  f == 3 { want[$1] = 1; if ($1 > smax) smax = $1; next } # post.csv: the frame steps
  END {
    W[0] = 0; for (s = 1; s <= smax || s <= ls[n]; s++) W[s] = W[s - 1] + ((s in w) ? w[s] : dt0)
    print "step,time"; a = 0; at = 0; k = 1
    for (s = 0; s <= smax; s++) {
      while (k <= n && ls[k] < s) { a = ls[k]; at = lt[k]; k++ }
      if (!(s in want)) continue
      if (k <= n && ls[k] == s) { print s "," lt[k]; continue }  # (as logged, digit for digit)
      if (k <= n) t = at + (lt[k] - at) * (W[s] - W[a]) / (W[ls[k]] - W[a])
      else t = at + W[s] - W[a]
      printf "%d,%.15g\n", s, t
    }
  }' f=1 "$dtlog" f=2 "$out/densification.csv" f=3 "$out/post.csv" > "$frame_times"
"$root/scripts/logged_times.sh" "$frame_times" "$out/post.csv"
rm -f "$frame_times"
echo "run_case: $out/post.csv ($(($(wc -l < "$out/post.csv") - 1)) frames), $out/post_vtk/sinter.pvd"
awk -F, 'NR == 2 { printf "  first frame: variance %.4g, coordination %.3g\n", $5, $7 }
         END { printf "  last frame:  step %s, time %s s, densification %.4g, variance %.4g, theta %.3g deg, coordination %.3g\n", $1, $2, $4, $5, $6, $7 }' \
  "$out/post.csv"

# plots (postprocess/plot: variance, theta and densification against densification and time)
if [[ -x $root/postprocess/plot ]]; then
  "$root/postprocess/plot" -o "$out/plots" --title "System 1, 22 um, 1050 C, eta 0.001" "System 1=$out/post.csv" \
    | sed 's/^/  /' || echo "run_case: postprocess/plot failed"
else
  { echo "label,step,time,n,densification,variance,theta_mean_deg,coordination_mean"
    awk 'NR > 1 { print "System 1," $0 }' "$out/post.csv"; } > "$out/case.csv"
  "$root/scripts/sweep_plot.sh" fig9 "$out/case.csv" "$out/case" "massless" || true
fi
ls "$out"/plots/*.png "$out"/*.png 2> /dev/null | sed 's/^/  /' || true

# a ParaView picture (spheres coloured by coordination, like the paper's Fig. 1) of the first and last frames
if [[ -x $root/postprocess/render ]] && command -v pvbatch > /dev/null; then
  # Sorted on the step in the file name (an '_' in $out would shift sort -t_ fields). (Not `| head -1`:
  # under pipefail, sort writing after head has left fails the script with SIGPIPE.)
  mapfile -t frames < <(printf '%s\n' "$out"/post_vtk/sinter_*.vtp | sed 's/.*_\([0-9]*\)\.vtp$/\1 &/' |
    sort -n | cut -d' ' -f2-)
  for f in "${frames[@]:0:1}" "${frames[@]: -1}"; do
    png=$out/$(basename "$f" .vtp).png
    if "$root/postprocess/render" "$f" "$png" --title "$(basename "$f" .vtp)" > "$out/render.log" 2>&1; then
      echo "  $png"
    else
      echo "run_case: postprocess/render failed (see $out/render.log)"; break
    fi
  done
else
  echo "run_case: no ParaView picture (postprocess/render or pvbatch missing; scripts/install-paraview.sh)"
fi
echo "run_case: done in $(($(date +%s) - start)) s"
