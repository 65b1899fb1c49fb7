#!/usr/bin/env bash
# extremes.sh LIGGGHTS CHECKER CASES WORK
# Two spheres at the extremes of every factor: radii 1 and 100 um, 850 and 1080 C, eta 0 and 2,
# beta 1 and 1e20, dt 0.01 and 1000 s, for the explicit, implicit and quasistatic integrators
# (96 runs of 300-2000 steps, reaching up to 0.003 tau). Each run must either finish, with finite
# output inside the error bound of two_sphere_check (whatever that bound is), or stop with a message
# that says what to choose instead. A run that takes more than 120 s counts as a stall. Then a contact
# forming at zero overlap during the run, and isolated spheres.
set -uo pipefail
liggghts=$1 checker=$2 cases=$3 work=$4
mkdir -p "$work" && cd "$work" || exit 2
# judge NAME STATUS OUTPUT CHECK...: counts a run as finished (CHECK passes on its finite CSV), refused
# (a message with advice) or failed (a stall, NaN, a wrong result, an error without advice).
judge() {
  local name=$1 status=$2 output=$3 verdict
  shift 3
  if ((status == 124)); then
    echo "STALL  $name: no result within 120 s"; failures=$((failures + 1))
  elif ((status == 0)); then
    if grep -Eqi 'nan|inf' "$name.csv"; then
      echo "NAN    $name"; failures=$((failures + 1))
    elif ! verdict=$("$@" 2>&1); then
      echo "WRONG  $name: $verdict" | head -3; failures=$((failures + 1))
    else
      finished=$((finished + 1))
    fi
  elif grep -Eq 'Choose timestep <=|Choose a smaller timestep|Stable here: massScaling >=|conjugate gradients stopped .*; raise' <<<"$output"; then
    refused=$((refused + 1))
    echo "refused $name: $(grep -Eo 'explicit [a-z]+ dashpot unstable|would change by [0-9.e+]+|would move by [0-9.e+]+ radii|conjugate gradients stopped' <<<"$output" | head -1)"
  else
    echo "ERROR  $name (status $status) without advice:"; grep -m2 ERROR <<<"$output"; failures=$((failures + 1))
  fi
}

# last_overlap_within NAME LOW HIGH: the last h of NAME.csv lies in (LOW, HIGH).
last_overlap_within() {
  local h
  h=$(tail -1 "$1.csv" | cut -d, -f2)
  awk -v h="$h" -v lo="$2" -v hi="$3" 'BEGIN { if (h > lo && h < hi) exit 0; print "h = " h; exit 1 }'
}

runs=0 finished=0 refused=0 failures=0
for radius in 1e-6 100e-6; do
  for temperature in 1123.15 1353.15; do
    # tau = R*^4 / (8 Delta_b gamma_s) for equal copper spheres (sintering_law.h).
    tau=$(awk -v r="$radius" -v t="$temperature" 'BEGIN {
      db = 1.18e-29 * 5.12e-15 * exp(-1.05e5 / (8.314462618 * t)) / (1.380649e-23 * t);
      printf "%.6g", r^4 / (8 * db * 1.72) }')
    for eta in 0 2; do
      for beta in 1 1e20; do
        for dt in 0.01 1000; do
          steps=$(awk -v tau="$tau" -v dt="$dt" 'BEGIN { n = 0.003 * tau / dt; if (n < 300) n = 300; if (n > 2000) n = 2000; printf "%d", n }')
          tend=$(awk -v n="$steps" -v dt="$dt" 'BEGIN { printf "%.6g", n * dt }')
          for integrator in explicit implicit quasistatic; do
            name=r${radius}_T${temperature}_eta${eta}_beta${beta}_dt${dt}_${integrator}
            runs=$((runs + 1))
            output=$(timeout 120 stdbuf -oL "$liggghts" -in "$cases/two_spheres/in.two_spheres" -log none -echo none \
              -var cases "$cases" -var out "$name.csv" -var radius1 "$radius" -var radius2 "$radius" \
              -var temperature "$temperature" -var eta "$eta" -var beta "$beta" -var dt "$dt" -var h0 0.01 \
              -var tend "$tend" -var integrator "$integrator" 2>&1)
            judge "$name" $? "$output" "$checker" --csv "$name.csv" --radius1 "$radius" --radius2 "$radius" \
              --temperature "$temperature" --beta "$beta" --dt "$dt" --h0 0.01 --max-final-tolerance 1e300
          done
        done
      done
    done
  done
done
# A contact that forms during the run (a gap of 0.001 R*, closed at 1 nm/s), and two isolated spheres
# at rest (a gap of 0.5 R*): finite output, the new contact sintering (h > 0 at the end), the isolated pair
# not moving; or a refusal with advice.
for integrator in explicit implicit quasistatic; do
  for setting in "1 10" "1e12 1" "1e18 1"; do
    read -r beta dt <<<"$setting"
    for gap in -0.001 -0.5; do
      name=gap${gap}_beta${beta}_dt${dt}_${integrator}
      approach=1e-9
      [[ $gap == -0.5 ]] && approach=0
      runs=$((runs + 1))
      output=$(timeout 120 stdbuf -oL "$liggghts" -in "$cases/two_spheres/in.two_spheres" -log none -echo none \
        -var cases "$cases" -var out "$name.csv" -var beta "$beta" -var dt "$dt" -var h0 "$gap" -var un0 "$approach" \
        -var tend 2e4 -var integrator "$integrator" 2>&1)
      status=$?
      if [[ $gap == -0.001 ]]; then # the new contact sinters
        judge "$name" $status "$output" last_overlap_within "$name" 0 1
      else # the isolated spheres stay apart
        judge "$name" $status "$output" last_overlap_within "$name" -1 -2.2e-6
      fi
    done
  done
done

echo "$runs runs: $finished finished inside their error bound, $refused refused with advice, $failures failed"
((failures == 0 && finished > 0 && refused > 0))
