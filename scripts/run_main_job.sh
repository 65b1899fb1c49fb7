#!/usr/bin/env bash
# Main job: two 22 um copper spheres sintering at 1050 C (implicit dashpot, beta = 1, dt = 10 s),
# compared with the exact quasi-static solution. Output in results/two_spheres/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
out=$root/results/two_spheres
mkdir -p "$out"
cd "$root"
args=(radius1 22e-6 radius2 22e-6 temperature 1323.15 beta 1 dt 10 h0 0.01)
vars=() checks=()
for ((k = 0; k < ${#args[@]}; k += 2)); do
  vars+=(-var "${args[k]}" "${args[k + 1]}")
  checks+=("--${args[k]}" "${args[k + 1]}")
done
"$build/bin/liggghts-sinter" -in cases/two_spheres/in.two_spheres -log "$out/log.liggghts" -screen none \
  "${vars[@]}" -var eta 0 -var tend 3e5 -var integrator implicit -var out "$out/h.csv"
echo "two-sphere run written to $out/h.csv"
"$build/bin/two_sphere_check" --csv "$out/h.csv" "${checks[@]}"
