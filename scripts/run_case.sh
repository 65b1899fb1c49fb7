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
#     --out DIR   default results/case (results/case_quick with --quick)
#     -var ...    passed to LIGGGHTS (cases/system1/in.system1), e.g. -var eta 0.1; they take precedence over
#                 the massless settings below (at another radius or temperature also scale dtMax like
#                 tau ~ R^4 / Delta_b(T), as scripts/sweep.sh does)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
liggghts=${LIGGGHTS_SINTER:-$root/build/bin/liggghts-sinter}
quick="" out="" vars=()
while (($#)); do
  case $1 in
    --quick) quick=1 ;;
    --out) out=$2; shift ;;
    -var) vars+=(-var "$2" "$3"); shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "run_case.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[[ -x $liggghts ]] || { echo "run_case.sh: $liggghts not built (cmake --build build)" >&2; exit 1; }
if [[ -n $quick ]]; then
  out=${out:-$root/results/case_quick}
  vars=(-var natoms 150 -var endDensification 0.10 "${vars[@]}")
else
  out=${out:-$root/results/case}
fi
# The massless regime of scripts/sweep.sh at 22 um / 1050 C (the first -var of a name wins in LIGGGHTS).
vars+=(-var integrator quasistatic -var beta 1 -var cgTolerance 1e-6 -var cgMaxIterations 20000
  -var timestepping adaptive -var dt 0.015625 -var dtMax 64 -var dtMin 6.4e-07 -var neckChange 0.3
  -var neckFloor 0.2 -var displacement 0.01 -var maxDisplacement 1 -var checkEvery 31)
rm -rf "$out" && mkdir -p "$out"
out=$(cd "$out" && pwd)

echo "run_case: packing and sintering (System 1) -> $out  [log: $out/log.liggghts]"
start=$(date +%s)
stdbuf -oL "$liggghts" -in "$root/cases/system1/in.system1" -var cases "$root/cases" -var out "$out" \
  "${vars[@]}" -log "$out/log.liggghts" > "$out/screen.txt" 2>&1 || {
  grep -a -A3 ERROR "$out/screen.txt" || tail -20 "$out/screen.txt"; exit 1; }
grep -a -E '^(packing|sintering):' "$out/screen.txt" | sed 's/^/  /'
echo "run_case: LIGGGHTS took $(($(date +%s) - start)) s"

post=""
for p in "${SINTER_POST:-}" "$root/build/bin/sinter-post" /work/build-post/bin/sinter-post; do
  [[ -n $p && -x $p ]] && { post=$p; break; }
done
[[ -n $post ]] || post=$(command -v sinter-post || true)
if [[ -z $post ]]; then
  echo "run_case: sinter-post not built: outputs are $out/densification.csv, sinter.dump and vtk/"; exit 0
fi
dt=$(sed -n 's/.* dt=\([^ ]*\) .*/\1/p' "$out/summary.txt")
"$post" --csv "$out/post.csv" --dt "$dt" --vtk "$out/post_vtk" "$out/sinter.dump" 2> "$out/post.err"
"$root/scripts/logged_times.sh" "$out/densification.csv" "$out/post.csv"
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
  # (Not `| head -1`: under pipefail, sort writing after head has left fails the script with SIGPIPE.)
  mapfile -t frames < <(ls "$out"/post_vtk/sinter_*.vtp | sort -t_ -k3 -n)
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
