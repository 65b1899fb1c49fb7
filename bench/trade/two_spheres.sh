#!/usr/bin/env bash
# Speed against accuracy on two equal 22 um copper spheres at 1050 C, from h0 = 0.01 R* to
# t = 3e5 s (h = 0.22 R*), against the exact quasi-static solution (bench/README.md, "Speed versus accuracy").
#   bash bench/trade/two_spheres.sh [OUT]          (OUT default results/trade)
# Schemes: explicit over a beta grid from its stability limit up (dt = 1 s), the per-contact implicit
# dashpot and fix sinter/implicit (with and without neck averaging, which makes an isolated pair exact)
# over a dt grid (beta = 1), fix sinter/implicit with fix sinter/adapt over neck tolerances. Writes OUT/two_spheres.tsv, OUT/two_spheres.md and OUT/two_spheres.png.
# A run that fails other than by the expected refusals (explicit dashpot unstable, maxOverlapChange), or
# whose output or check is missing, is a FAILED row; the script then exits 1 (2 for bad arguments).
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
case ${1:-} in
  -h | --help) sed -n '2,/^set -uo/p' "$0" | sed '$d'; exit 0 ;;
  -*) echo "two_spheres.sh: unknown option '$1' (usage: two_spheres.sh [OUT])" >&2; exit 2 ;;
esac
(($# <= 1)) || { echo "two_spheres.sh: one output directory at most, got $# arguments: $* (usage: two_spheres.sh [OUT])" >&2; exit 2; }
[[ $# == 0 || -n $1 ]] || { echo "two_spheres.sh: OUT '' is empty (usage: two_spheres.sh [OUT])" >&2; exit 2; }
out=${1:-$root/results/trade}
exe=$(realpath -e "${LIGGGHTS_SINTER:-$root/build/bin/liggghts-sinter}") || { echo "two_spheres.sh: no liggghts-sinter (LIGGGHTS_SINTER or build/bin)" >&2; exit 1; }
checker=$(realpath -e "${TWO_SPHERE_CHECK:-$root/build/bin/two_sphere_check}") || { echo "two_spheres.sh: no two_sphere_check (TWO_SPHERE_CHECK or build/bin)" >&2; exit 1; }
mkdir -p "$out/two_spheres" && out=$(cd "$out" && pwd) || exit 1 # (absolute: the runs write from OUT/two_spheres)
cd "$out/two_spheres" || exit 1
failed=0
fail_row() { # LABEL WALL WHY
  printf '%s\tFAILED: %s\t\t\t%s\t\t\n' "$1" "$3" "$2" >>"$out/two_spheres.tsv"
  echo "two_spheres.sh: FAILED $1: $3" >&2
  failed=$((failed + 1))
}
common=(radius1 22e-6 radius2 22e-6 temperature 1323.15 h0 0.01)
tend=3e5

configs=()
for beta in 1e17 2e17 5e17 1e18 1e19 1e20; do configs+=("explicit beta=$beta dt=1|integrator explicit beta $beta dt 1"); done
for dt in 0.1 1 10 100 1000; do configs+=("implicit dt=$dt|integrator implicit beta 1 dt $dt"); done
for dt in 0.1 1 10 100 1000; do configs+=("quasistatic dt=$dt|integrator quasistatic beta 1 dt $dt"); done
for dt in 0.1 1 10 100; do
  configs+=("quasistatic-no-averaging dt=$dt|integrator quasistatic beta 1 dt $dt neckAveraging no")
done
for tol in 0.1 0.03 0.01 0.003 0.001; do
  configs+=("quasistatic adaptive neckChange=$tol|integrator quasistatic beta 1 dt 0.1 timestepping adaptive neckChange $tol dtMin 1e-3 dtMax 1e5")
done

printf 'scheme\tstatus\tsteps\tforce_evaluations\twall_s\tmax_error\tfinal_error\n' >"$out/two_spheres.tsv"
for config in "${configs[@]}"; do
  label=${config%%|*}
  read -ra settings <<<"${config#*|}"
  vars=() checks=()
  set -- "${common[@]}" "${settings[@]}"
  while (($# >= 2)); do
    vars+=(-var "$1" "$2")
    case $1 in radius1 | radius2 | temperature | beta | dt | h0) checks+=("--$1" "$2") ;; neckChange) checks+=(--neck-change "$2") ;; esac
    shift 2
  done
  name=$(tr ' =' '__' <<<"$label")
  # This run's own files only, so that nothing of an earlier run is read as this one's.
  rm -f "$name.log" "$name.csv" "$name.screen"
  start=$(date +%s.%N)
  stdbuf -oL "$exe" -in "$root/cases/two_spheres/in.two_spheres" -log "$name.log" -var cases "$root/cases" \
    -var out "$name.csv" -var tend "$tend" "${vars[@]}" >"$name.screen" 2>&1
  status=$?
  wall=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.3f", e - s }')
  if ((status != 0)); then
    reason=$(grep -m1 -Eo 'explicit [a-z]+ dashpot unstable|would change by [0-9.e+]+' "$name.screen")
    if [[ -n $reason ]]; then
      printf '%s\trefused: %s\t\t\t%s\t\t\n' "$label" "$reason" "$wall" >>"$out/two_spheres.tsv"
    else
      fail_row "$label" "$wall" "exit status $status, see $out/two_spheres/$name.screen"
    fi
    continue
  fi
  # Last thermo row: step time dt h vn cgIterations forceEvaluations.
  read -r steps evaluations < <(awk '$1 ~ /^[0-9]+$/ && NF == 7 { s = $1; f = $7 } END { print s, f }' "$name.log" 2>/dev/null)
  verdict=$("$checker" --csv "$name.csv" "${checks[@]}" --max-final-tolerance 1e300 --min-rows 20 2>&1 | tail -1)
  max_error=$(grep -Eo 'max relative error [0-9.e+-]+' <<<"$verdict" | awk '{ print $4 }')
  final_error=$(grep -Eo 'final relative error [0-9.e+-]+' <<<"$verdict" | awk '{ print $4 }')
  if [[ -z ${steps:-} || -z ${evaluations:-} ]]; then
    fail_row "$label" "$wall" "exit status 0 but no thermo rows in $out/two_spheres/$name.log"
    continue
  fi
  if [[ -z $max_error || -z $final_error ]]; then
    fail_row "$label" "$wall" "two_sphere_check: ${verdict:-no output} ($out/two_spheres/$name.csv)"
    continue
  fi
  printf '%s\tok\t%s\t%s\t%s\t%s\t%s\n' "$label" "$steps" "$evaluations" "$wall" "$max_error" "$final_error" >>"$out/two_spheres.tsv"
done

{
  echo "| scheme | status | steps | force evaluations | wall [s] | max error of h(t) | error of h(t_end) |"
  echo "|---|---|---|---|---|---|---|"
  tail -n +2 "$out/two_spheres.tsv" | awk -F'\t' '{ printf "| %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5, $6, $7 }'
} >"$out/two_spheres.md"

# Error against cost, one series per scheme.
for scheme in explicit implicit "quasistatic-no-averaging" "quasistatic adaptive"; do
  awk -F'\t' -v s="$scheme" 'index($1, s) == 1 && $2 == "ok" && $6 > 0 { print $4, $6 }' "$out/two_spheres.tsv" \
    >"series_$(tr ' ' '_' <<<"$scheme").dat"
done
gnuplot <<GNUPLOT || { echo "two_spheres.sh: gnuplot failed: no $out/two_spheres.png" >&2; failed=$((failed + 1)); }
set terminal pngcairo size 1000,650 enhanced
set output "$out/two_spheres.png"
set logscale xy
set xlabel "force evaluations"
set ylabel "max relative error of h(t)"
set title "Two 22 {/Symbol m}m copper spheres, 1050 C, h_0 = 0.01 R* to t = 3e5 s: error against cost"
set key top right inside box opaque
set format x "10^{%T}"
set format y "10^{%T}"
set grid
plot "series_explicit.dat" using 1:2 with linespoints title "explicit, beta grid, dt = 1 s", \
     "series_implicit.dat" using 1:2 with linespoints title "implicit dashpot, dt grid, beta = 1", \
     "series_quasistatic-no-averaging.dat" using 1:2 with linespoints title "sinter/implicit neckAveraging no, dt grid, beta = 1", \
     "series_quasistatic_adaptive.dat" using 1:2 with linespoints title "sinter/implicit (neck averaging) + sinter/adapt: exact to round-off"
GNUPLOT
cat "$out/two_spheres.md"
if ((failed)); then
  echo "two_spheres.sh: $failed failure(s), see the FAILED rows of $out/two_spheres.md" >&2
  exit 1
fi
