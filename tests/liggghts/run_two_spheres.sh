#!/usr/bin/env bash
# run_two_spheres.sh LIGGGHTS CHECKER CASES WORKDIR name value ...
# Runs cases/two_spheres/in.two_spheres with the given -var pairs, then two_sphere_check on its CSV.
set -euo pipefail
liggghts=$1 checker=$2 cases=$3 work=$4
shift 4
mkdir -p "$work"
vars=() checks=()
while (($# >= 2)); do
  vars+=(-var "$1" "$2")
  case $1 in radius1 | radius2 | temperature | beta | dt | h0 | eta | ut0) checks+=("--$1" "$2") ;; esac
  [[ $1 == ut0 ]] && vars+=(-var slip "$work/slip.csv") && checks+=(--slip "$work/slip.csv")
  shift 2
done
stdbuf -oL "$liggghts" -in "$cases/two_spheres/in.two_spheres" -log "$work/log.liggghts" -echo none -screen none \
  -var cases "$cases" -var out "$work/h.csv" "${vars[@]}"
"$checker" --csv "$work/h.csv" "${checks[@]}"
