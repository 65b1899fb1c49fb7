#!/usr/bin/env bash
# run_two_spheres.sh INPUT LIGGGHTS CHECKER CASES WORKDIR name value ...
# Runs INPUT (cases/two_spheres/in.two_spheres or tests/liggghts/in.sphere_wall) with the given -var
# pairs, then two_sphere_check on its CSV. (Not -screen none: LIGGGHTS' mesh reader then writes to a null FILE.)
set -euo pipefail
input=$1 liggghts=$2 checker=$3 cases=$4 work=$5
shift 5
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
vars=() checks=()
while (($# >= 2)); do
  vars+=(-var "$1" "$2")
  case $1 in radius1 | radius2 | temperature | beta | dt | h0 | eta | ut0 | ramp) checks+=("--$1" "$2") ;; esac
  [[ $1 == wall ]] && checks+=(--wall 1)
  [[ $1 == neckChange ]] && checks+=(--neck-change "$2")
  [[ $1 == ut0 ]] && vars+=(-var slip "$work/slip.csv") && checks+=(--slip "$work/slip.csv")
  shift 2
done
stdbuf -oL "$liggghts" -in "$input" -log "$work/log.liggghts" -echo none -screen "$work/screen.txt" \
  -var cases "$cases" -var here "$here" -var out "$work/h.csv" "${vars[@]}"
"$checker" --csv "$work/h.csv" "${checks[@]}"
