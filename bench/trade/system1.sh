#!/usr/bin/env bash
# Speed against accuracy on System 1 of the paper (1185 equal 22 um copper spheres, 62 %, 1050 C,
# eta = 0.001), from one packing to densification 0.05, against a converged massless reference
# (fix sinter/implicit, beta = 1, dt = 0.25 s).
#   bash bench/trade/system1.sh [OUT] [--quick]       (OUT default results/trade)
# Errors: of the densification curve D(t) (max |D - D_ref| over the run, relative to the final D_ref) and of
# the variance-versus-densification curve (sinter-post; max difference relative to the variance range of
# the reference). Cost: steps, force evaluations (pair passes, or CG products), wall time.
# Writes OUT/system1.tsv, OUT/system1.md and OUT/system1.png (of the last invocation, full or --quick; the
# runs themselves in OUT/system1_to_0.05 or OUT/system1_to_0.01).
# Finished runs in OUT/system1_to_END are kept and reused by a later invocation if they were made by the
# same liggghts-sinter (sha256) with the same settings; another binary is refused, changed settings rerun.
# A run that fails other than by an expected refusal (unstable explicit dashpot, maxOverlapChange, CG
# stopped, lost atoms), or whose post-processing fails, is a FAILED row and the script exits 1.
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$root/results/trade
quick=0 nout=0
for arg in "$@"; do
  case $arg in
    --quick) quick=1 ;;
    -h | --help) sed -n '2,/^set -uo/p' "$0" | sed '$d'; exit 0 ;;
    -*) echo "system1.sh: unknown option '$arg' (usage: system1.sh [OUT] [--quick])" >&2; exit 2 ;;
    '') echo "system1.sh: OUT '' is empty (usage: system1.sh [OUT] [--quick])" >&2; exit 2 ;;
    *) out=$arg nout=$((nout + 1)) ;;
  esac
done
((nout <= 1)) || { echo "system1.sh: one output directory at most, got $nout: $* (usage: system1.sh [OUT] [--quick])" >&2; exit 2; }
exe=$(realpath -e "${LIGGGHTS_SINTER:-$root/build/bin/liggghts-sinter}") || { echo "system1.sh: no liggghts-sinter (LIGGGHTS_SINTER or build/bin)" >&2; exit 1; }
post=$(realpath -e "${SINTER_POST:-$root/build/bin/sinter-post}") || { echo "system1.sh: no sinter-post (SINTER_POST or build/bin)" >&2; exit 1; }
end=0.05
((quick)) && end=0.01
# The runs of each end densification apart: a full run after --quick into the same OUT had taken the
# quick runs as done. Absolute: the runs start from the repository.
mkdir -p "$out" && out=$(cd "$out" && pwd) || exit 1
work=$out/system1_to_$end
mkdir -p "$work" || exit 1
# Runs kept from an earlier invocation must come from the same binary.
sha=$(sha256sum "$exe" | cut -d' ' -f1)
if [[ -f $work/liggghts-sinter.sha256 ]]; then
  old=$(cat "$work/liggghts-sinter.sha256")
  [[ $old == "$sha" ]] || {
    echo "system1.sh: $work holds runs of another liggghts-sinter (sha256 ${old:0:16}, now ${sha:0:16} from $exe): remove it or choose another OUT" >&2
    exit 2
  }
elif [[ -f $work/pack.restart.txt ]]; then
  # Written by an older version of this script: nothing says which binary made its packing and runs.
  echo "system1.sh: $work has no record of the liggghts-sinter of its runs: the packing and every run are redone" >&2
  rm -f "$work/pack.restart.txt"
fi
echo "$sha" >"$work/liggghts-sinter.sha256"
# A private copy: the shared build directory may be rebuilt during a long run.
cp "$exe" "$work/liggghts-sinter" || exit 1
exe=$work/liggghts-sinter
failed=0

fixed=(-var checkEvery 20 -var vtkEvery 100000000 -var maxSteps 100000000) # every run's
run() { # name, then -var pairs
  local name=$1
  shift
  local settings="${fixed[*]} $*" # what the reuse of a finished run compares
  if [[ -f $work/$name/summary.txt && $(cat "$work/$name.settings" 2>/dev/null) == "$settings" ]]; then
    echo "system1.sh: $name: kept from an earlier invocation ($work/$name)" >&2
    return 0
  fi
  rm -f "$work/$name/summary.txt" "$work/$name.settings"
  local start status
  start=$(date +%s.%N)
  (cd "$root" && stdbuf -oL "$exe" -in cases/system1/in.system1 -var stage sinter -var packfile "$work/pack.restart" \
    -var out "$work/$name" -var endDensification "$end" "${fixed[@]}" \
    -log "$work/$name.log" "$@" >"$work/$name.screen" 2>&1)
  status=$?
  awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.2f\n", e - s }' >"$work/$name.wall"
  ((status == 0)) && [[ ! -f $work/$name/summary.txt ]] && { echo "ERROR (system1.sh): exit status 0 but no $work/$name/summary.txt" >>"$work/$name.screen"; status=1; }
  ((status == 0)) && echo "$settings" >"$work/$name.settings"
  return $status
}

if [[ ! -f $work/pack.restart.txt ]]; then # (the summary marks a finished packing)
  (cd "$root" && "$exe" -in cases/system1/in.system1 -var stage pack -var packfile "$work/pack.restart" \
    -var out "$work/pack" -log "$work/pack.log" >"$work/pack.screen" 2>&1) ||
    { echo "system1.sh: packing failed: $(grep -a -m1 ERROR "$work/pack.screen") (see $work/pack.screen)" >&2; exit 1; }
fi

qs=(-var integrator quasistatic -var beta 1 -var cgTolerance 1e-6 -var cgMaxIterations 20000)
run reference "${qs[@]}" -var dt 0.25 ||
  { echo "system1.sh: reference failed: $(grep -a -m1 ERROR "$work/reference.screen") (see $work/reference.screen)" >&2; exit 1; }

configs=(
  "sinter/implicit dt=1|${qs[*]} -var dt 1"
  "sinter/implicit dt=4|${qs[*]} -var dt 4"
  "sinter/implicit dt=16|${qs[*]} -var dt 16"
  "sinter/implicit dt=64|${qs[*]} -var dt 64"
  "sinter/implicit adaptive neckChange=0.03|${qs[*]} -var dt 0.01 -var timestepping adaptive -var neckChange 0.03 -var neckFloor 0.05 -var dtMin 1e-4 -var dtMax 1000"
  "sinter/implicit adaptive neckChange=0.1|${qs[*]} -var dt 0.01 -var timestepping adaptive -var neckChange 0.1 -var neckFloor 0.05 -var dtMin 1e-4 -var dtMax 1000"
  "sinter/implicit adaptive neckChange=0.3 neckFloor=0.2|${qs[*]} -var dt 0.01 -var timestepping adaptive -var neckChange 0.3 -var neckFloor 0.2 -var displacement 0.02 -var dtMin 1e-4 -var dtMax 1000"
  "implicit beta=6.25e14 dt=5|-var integrator implicit -var beta 6.25e14 -var dt 5"
  "implicit beta=6.25e14 dt=1|-var integrator implicit -var beta 6.25e14 -var dt 1"
  "implicit beta=1e13 dt=0.1|-var integrator implicit -var beta 1e13 -var dt 0.1"
  "explicit beta=1e15 dt=0.001|-var integrator explicit -var beta 1e15 -var dt 0.001"
  "explicit beta=1e16 dt=0.01|-var integrator explicit -var beta 1e16 -var dt 0.01"
  "explicit beta=1e17 dt=0.1|-var integrator explicit -var beta 1e17 -var dt 0.1"
  "explicit beta=1e18 dt=1|-var integrator explicit -var beta 1e18 -var dt 1"
  "explicit beta=3e18 dt=1|-var integrator explicit -var beta 3e18 -var dt 1"
  "explicit beta=1e19 dt=1|-var integrator explicit -var beta 1e19 -var dt 1"
)
((quick)) && configs=("${configs[0]}" "${configs[7]}" "${configs[13]}")

# Reference curves: D(t), and variance against densification from sinter-post.
rm -f "$work/reference.post.csv"
"$post" --csv "$work/reference.post.csv" "$work/reference/sinter.dump" >"$work/reference.post.log" 2>&1 ||
  { echo "system1.sh: sinter-post failed on the reference: $(tail -1 "$work/reference.post.log") (see $work/reference.post.log)" >&2; exit 1; }

printf 'scheme\tstatus\tsteps\tforce_evaluations\twall_s\tdensification_error\tvariance_error\n' >"$work/../system1.tsv"
fail_row() { # LABEL WALL WHY
  printf '%s\tFAILED: %s\t\t\t%s\t\t\n' "$1" "$3" "$2" >>"$work/../system1.tsv"
  echo "system1.sh: FAILED $1: $3" >&2
  failed=$((failed + 1))
}
for config in "${configs[@]}"; do
  label=${config%%|*}
  read -ra settings <<<"${config#*|}"
  name=$(tr ' =/' '___' <<<"$label")
  run "$name" "${settings[@]}"
  status=$?
  if ((status != 0)); then
    reason=$(grep -m1 -aEo 'explicit [a-z]+ dashpot unstable|would change by [0-9.e+]+|conjugate gradients stopped|Lost atoms' "$work/$name.screen")
    if [[ -n $reason ]]; then
      printf '%s\trefused: %s\t\t\t%s\t\t\n' "$label" "$reason" "$(cat "$work/$name.wall")" >>"$work/../system1.tsv"
    else
      fail_row "$label" "$(cat "$work/$name.wall")" "exit status $status$(grep -a -m1 ERROR "$work/$name.screen" | sed 's/^/: /'), see $work/$name.screen"
    fi
    continue
  fi
  steps=$(grep -o 'steps=[0-9]*' "$work/$name/summary.txt" | cut -d= -f2)
  evaluations=$(grep -o 'forceEvaluations=[0-9.e+]*' "$work/$name/summary.txt" | cut -d= -f2)
  # D(t): linear interpolation of the reference at each time of the run.
  d_error=$(awk -F, 'BEGIN { n = 0; k = 0 } NR == FNR { if (FNR > 1) { rt[n] = $2; rd[n] = $3; n++ } next }
    FNR > 1 { t = $2; d = $3; while (k < n - 2 && rt[k + 1] < t) k++
      if (t > rt[n - 1]) next
      w = (t - rt[k]) / (rt[k + 1] - rt[k]); ref = rd[k] + w * (rd[k + 1] - rd[k])
      e = d - ref; if (e < 0) e = -e; if (e > worst) worst = e }
    END { printf "%.4g", worst / rd[n - 1] }' "$work/reference/densification.csv" "$work/$name/densification.csv")
  rm -f "$work/$name.post.csv"
  if ! "$post" --csv "$work/$name.post.csv" "$work/$name/sinter.dump" >"$work/$name.post.log" 2>&1; then
    fail_row "$label" "$(cat "$work/$name.wall")" "sinter-post: $(tail -1 "$work/$name.post.log"), see $work/$name.post.log"
    continue
  fi
  # variance(densification): interpolation of the reference at each densification of the run.
  v_error=$(awk -F, 'BEGIN { n = 0 } NR == FNR { if (FNR > 1) { rd[n] = $4; rv[n] = $5; if (n == 0 || $5 > vmax) vmax = $5; if (n == 0 || $5 < vmin) vmin = $5; n++ } next }
    FNR > 1 { d = $4; v = $5; if (d < rd[0] || d > rd[n - 1]) next
      k = 0; while (k < n - 2 && rd[k + 1] < d) k++
      w = (rd[k + 1] > rd[k]) ? (d - rd[k]) / (rd[k + 1] - rd[k]) : 0; ref = rv[k] + w * (rv[k + 1] - rv[k])
      e = v - ref; if (e < 0) e = -e; if (e > worst) worst = e }
    END { range = vmax - vmin; if (range <= 0) range = 1; printf "%.4g", worst / range }' "$work/reference.post.csv" "$work/$name.post.csv")
  printf '%s\tok\t%s\t%s\t%s\t%s\t%s\n' "$label" "$steps" "$evaluations" "$(cat "$work/$name.wall")" "$d_error" "$v_error" >>"$work/../system1.tsv"
done

reference_steps=$(grep -o 'steps=[0-9]*' "$work/reference/summary.txt" | cut -d= -f2)
reference_evaluations=$(grep -o 'forceEvaluations=[0-9.e+]*' "$work/reference/summary.txt" | cut -d= -f2)
{
  echo "System 1 to densification $end ($work)."
  echo
  echo "Reference: fix sinter/implicit, beta = 1, dt = 0.25 s: $reference_steps steps, $reference_evaluations force evaluations, $(cat "$work/reference.wall") s."
  echo
  echo "| scheme | status | steps | force evaluations | wall [s] | error of D(t) | error of variance(D) |"
  echo "|---|---|---|---|---|---|---|"
  tail -n +2 "$work/../system1.tsv" | awk -F'\t' '{ printf "| %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5, $6, $7 }'
} >"$work/../system1.md"

for scheme in explicit "implicit beta" "sinter/implicit dt" "sinter/implicit adaptive"; do
  awk -F'\t' -v s="$scheme" 'index($1, s) == 1 && $2 == "ok" && $6 > 0 { print $4, $6 }' "$work/../system1.tsv" \
    >"$work/series_$(tr ' /' '__' <<<"$scheme").dat"
done
gnuplot <<GNUPLOT || { echo "system1.sh: gnuplot failed: no $out/system1.png" >&2; failed=$((failed + 1)); }
set terminal pngcairo size 1000,650 enhanced
set output "$work/../system1.png"
set logscale xy
set format x "10^{%T}"
set format y "10^{%T}"
set xlabel "force evaluations"
set ylabel "max error of D(t) / D_{end}"
set title "System 1 (1185 spheres, 22 {/Symbol m}m, 1050 C, {/Symbol h} = 0.001) to (D-D_0)/D_0 = $end: error against cost"
set key top right inside box opaque
set grid
plot "$work/series_explicit.dat" using 1:2 with linespoints title "explicit, beta grid (dt = 1e-18 s x beta)", \
     "$work/series_implicit_beta.dat" using 1:2 with linespoints title "implicit dashpot", \
     "$work/series_sinter_implicit_dt.dat" using 1:2 with linespoints title "sinter/implicit, dt grid, beta = 1", \
     "$work/series_sinter_implicit_adaptive.dat" using 1:2 with linespoints title "sinter/implicit + sinter/adapt"
GNUPLOT
cat "$work/../system1.md"
if ((failed)); then
  echo "system1.sh: $failed failure(s), see the FAILED rows of $out/system1.md" >&2
  exit 1
fi
