#!/usr/bin/env bash
# sinter-post benchmark (not a test): time per frame of reading + parsing and of each analysis step,
# next to plain reading of the same file (cat FILE > /dev/null), for a synthetic 10^6-particle series.
#
#   bench/postprocess/run.sh [-b BUILD_DIR] [-n PARTICLES] [-f FRAMES] [-r REPETITIONS] [-w WORK_DIR]
#
# Defaults: build, 1000000 particles, 4 frames, 5 repetitions, work dir /tmp/sinter-post-bench. The series
# (LIGGGHTS-like columns id type x y z ix iy iz vx vy vz fx fy fz radius, 6 significant digits, ~130 MB
# per frame) is written once by build/bin/sinter-post-gen and kept for later runs. Reports medians over
# the repetitions; the file stays in the page cache, so `cat` measures memory bandwidth, not the disk.
set -euo pipefail

build=build particles=1000000 frames=4 reps=5 work=/tmp/sinter-post-bench
while getopts "b:n:f:r:w:" opt; do
  case $opt in
    b) build=$OPTARG ;; n) particles=$OPTARG ;; f) frames=$OPTARG ;; r) reps=$OPTARG ;; w) work=$OPTARG ;;
    *) sed -n '2,10s/^# \{0,1\}//p' "$0" >&2; exit 2 ;;
  esac
done
post=$build/bin/sinter-post gen=$build/bin/sinter-post-gen
[[ -x $post && -x $gen ]] || { echo "run.sh: build first: cmake --build $build -j2 (need $post, $gen)" >&2; exit 1; }
mkdir -p "$work"
dump=$work/series_${particles}_${frames}.dump
[[ -s $dump ]] || { echo "generating $dump ..."; "$gen" "$particles" "$frames" "$dump"; }
bytes=$(stat -c %s "$dump")

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
now() { date +%s.%N; }

declare -A samples
steps=("read+parse" "map ids" "volume" "variance" "theta" "coordination" "analysis (sum of steps)"
       "reference (first frame)")
cat "$dump" > /dev/null # warm the page cache
for ((r = 0; r < reps; ++r)); do
  t0=$(now); cat "$dump" > /dev/null; t1=$(now)
  samples[cat]+="$(awk -v a="$t0" -v b="$t1" -v f="$frames" 'BEGIN {print (b - a) / f}') "
  "$post" "$dump" --timing --csv "$work/out.csv" 2> "$work/timing.txt"
  for step in "${steps[@]}"; do
    value=$(awk -v s="$step" 'index($0, "  " s " ") == 1 {print $NF}' "$work/timing.txt")
    samples[$step]+="$value "
  done
done

printf 'sinter-post benchmark: %d particles, %d frames, %.0f MB per frame, median of %d runs, %s\n' \
  "$particles" "$frames" "$(awk -v b="$bytes" -v f="$frames" 'BEGIN {print b / f / 1e6}')" "$reps" \
  "$(nproc) cores"
printf '  %-26s %12s %12s\n' "step" "s per frame" "MB/s"
row() {
  local m; m=$(tr ' ' '\n' <<< "${samples[$1]}" | grep . | median)
  printf '  %-26s %12.4f %12s\n' "$1" "$m" "${2:+$(awk -v b="$bytes" -v f="$frames" -v t="$m" 'BEGIN {printf "%.0f", b / f / t / 1e6}')}"
  eval "median_${3:-x}=$m"
}
row cat mbs cat
for step in "${steps[@]}"; do
  case $step in read+parse) row "$step" mbs parse ;; analysis*) row "$step" "" analysis ;; *) row "$step" ;; esac
done
awk -v c="$median_cat" -v p="$median_parse" -v a="$median_analysis" 'BEGIN {
  printf "  parse speed / raw read speed: %.3f (goal >= 0.333)\n", c / p
  printf "  analysis time / parse time:   %.3f (goal <= 1)\n", a / p }'
