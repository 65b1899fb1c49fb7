#!/usr/bin/env bash
# same_csv.sh WORK RTOL LIGGGHTS CASES name value ... -- name value ...
# Runs cases/two_spheres/in.two_spheres with each set of -var pairs and checks that the two CSV files
# (t,h,a,vn) agree row by row to the relative tolerance RTOL (0: byte-identical).
set -euo pipefail
work=$1 rtol=$2 liggghts=$3 cases=$4
shift 4
mkdir -p "$work" && cd "$work"
first=() second=()
while (($# > 0)) && [[ $1 != -- ]]; do first+=(-var "$1" "$2"); shift 2; done
shift
while (($# > 0)); do second+=(-var "$1" "$2"); shift 2; done
run() { stdbuf -oL "$liggghts" -in "$cases/two_spheres/in.two_spheres" -log none -echo none -screen none \
  -var cases "$cases" "$@"; }
run -var out first.csv "${first[@]}"
run -var out second.csv "${second[@]}"
if [[ $rtol == 0 ]]; then cmp first.csv second.csv && echo "identical: $(wc -l <first.csv) lines"; exit; fi
paste -d, first.csv second.csv | awk -F, -v rtol="$rtol" '
  NR == 1 { next }
  { for (k = 1; k <= 4; ++k) { a = $k; b = $(k + 4); s = (a < 0 ? -a : a); if (s == 0) s = 1e-300
      d = (a - b) / s; if (d < 0) d = -d; if (d > worst) worst = d } rows++ }
  END { printf "%d rows, max relative difference %g (tolerance %g)\n", rows, worst, rtol; exit !(rows >= 200 && worst <= rtol) }'
