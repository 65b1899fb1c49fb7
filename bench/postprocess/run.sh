#!/usr/bin/env bash
# sinter-post benchmark (not a test): time per frame of reading + parsing and of each analysis step,
# next to plain reading of the same file (cat FILE > /dev/null), for a synthetic 10^6-particle series.
#
#   bench/postprocess/run.sh [-b BUILD_DIR] [-n PARTICLES] [-f FRAMES] [-r REPETITIONS] [-w WORK_DIR] [-t THREADS]
#                            [-o lattice|random|inserted|both|all] [-z]
#
# Defaults: build, 1000000 particles, 4 frames, 5 repetitions, work dir /tmp/sinter-post-bench, threads:
# sinter-post's default (all cores), both orders. The series (LIGGGHTS-like columns id type x y z ix iy iz
# vx vy vz fx fy fz radius, 6 significant digits, ~130 MB per frame; each frame shrunk by 1 % and
# jittered) is written once by sinter-post-gen and kept, with the particles in lattice order (near ones
# near in the file), in a random order of the lines, or `inserted`: the random order of the positions
# with the ids 1..N in file order (as LIGGGHTS numbers particles inserted at random places, and writes
# them with dump_modify sort id). `both` (the default) is lattice and random, `all` adds inserted.
# -z: the series as one gzip file per frame (`gzip -6`, as LIGGGHTS writes `dump ... post/dump*.gz`),
# made once next to the plain one; the raw read is then `zcat FILES > /dev/null`.
# Reports, per order, medians over the repetitions of sinter-post --timing: the first frame (which also
# sets up the reference and finds its pairs) and the mean of the later frames, the load average before
# and after, and the ratios of the goals, also over the whole series (and from how many frames on the
# whole run analyses no slower than it parses). The file stays in the page cache, so `cat` measures memory
# bandwidth, not the disk. A series is written under a temporary name and renamed when complete, so an
# interrupted generation is not taken for a series later. Exit status 2 for bad options, 1 if a run fails.
set -euo pipefail

build=build particles=1000000 frames=4 reps=5 work=/tmp/sinter-post-bench threads=() orders=(lattice random)
gzip=0
usage() { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//p}' "$0"; }
die() { echo "run.sh: $*" >&2; exit 2; }
whole() { # OPTION VALUE MIN WHAT
  [[ $2 =~ ^[0-9]+$ && $2 -ge $3 ]] || die "-$1 '$2': $4 must be a whole number >= $3"
}
while getopts "b:n:f:r:w:t:o:zh" opt; do
  case $opt in
    b) build=$OPTARG ;;
    n) whole n "$OPTARG" 1 "the number of particles"; particles=$OPTARG ;;
    f) whole f "$OPTARG" 2 "the number of frames (the later frames' times need a second one)"; frames=$OPTARG ;;
    r) whole r "$OPTARG" 1 "the number of repetitions"; reps=$OPTARG ;;
    w) [[ -n $OPTARG ]] || die "-w '': needs a directory"; work=$OPTARG ;;
    t) whole t "$OPTARG" 1 "the number of threads"; threads=(--threads "$OPTARG") ;;
    o) case $OPTARG in both) orders=(lattice random) ;; all) orders=(lattice random inserted) ;;
         lattice | random | inserted) orders=("$OPTARG") ;;
         *) die "-o takes lattice, random, inserted, both or all, not '$OPTARG'" ;; esac ;;
    z) gzip=1 ;;
    h) usage; exit 0 ;;
    *) usage >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
(($# == 0)) || die "unexpected argument '$1' (all settings are options; see -h)"
post=$build/bin/sinter-post gen=$build/bin/sinter-post-gen tmp=""
trap '[[ -z $tmp ]] || rm -rf "$tmp"' EXIT
[[ -x $post && -x $gen ]] || { echo "run.sh: build first: cmake --build $build -j2 (need $post, $gen)" >&2; exit 1; }
mkdir -p "$work"
median() { tr ' ' '\n' | grep . | sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
steps=("read+parse" "reference pairs" "map ids" "volume" "variance" "theta" "coordination"
       "analysis (sum of steps)")

measure() { # ORDER
  local order=$1 dump=$work/series_${particles}_${frames}_$1.dump
  if [[ ! -s $dump ]]; then
    echo "generating $dump ..."
    tmp=$dump.part$$
    "$gen" "$particles" "$frames" "$tmp" 0.99 "$order" || { echo "run.sh: sinter-post-gen failed (exit $?) on $tmp" >&2; exit 1; }
    mv "$tmp" "$dump"
    tmp=""
  fi
  local per_frame_mb cat_samples="" load_start r step a b files=("$dump") reader=cat
  per_frame_mb=$(awk -v b="$(stat -c %s "$dump")" -v f="$frames" 'BEGIN {print b / f / 1e6}')
  if ((gzip)); then # one gzip file per frame, frame_0.dump.gz ...
    local dir=${dump%.dump}_gz
    if [[ -d $dir ]]; then
      for ((r = 0; r < frames; ++r)); do
        [[ -s $dir/frame_$r.dump.gz && ! -e $dir/frame_$r.dump ]] ||
          { echo "run.sh: $dir is incomplete (frame_$r.dump.gz; an interrupted compression): remove it" >&2; exit 1; }
      done
    fi
    [[ -d $dir ]] || {
      echo "compressing $dump into $dir ..."
      tmp=$dir.part$$
      rm -rf "$tmp" && mkdir -p "$tmp"
      awk -v d="$tmp" '/^ITEM: TIMESTEP/ {if (out) close(out); out = sprintf("%s/frame_%d.dump", d, n++)} {print > out}' "$dump"
      gzip -6 -f "$tmp"/frame_*.dump
      mv "$tmp" "$dir"
      tmp=""
    }
    files=() reader=zcat
    for ((r = 0; r < frames; ++r)); do files+=("$dir/frame_$r.dump.gz"); done
  fi
  declare -A first later
  cat "${files[@]}" > /dev/null # into the page cache
  load_start=$(cut -d' ' -f1-3 /proc/loadavg)
  for ((r = 0; r < reps; ++r)); do
    t0=$(date +%s.%N); "$reader" "${files[@]}" > /dev/null; t1=$(date +%s.%N)
    cat_samples+="$(awk -v a="$t0" -v b="$t1" -v f="$frames" 'BEGIN {print (b - a) / f}') "
    "$post" "${files[@]}" --timing --csv "$work/out.csv" "${threads[@]}" 2> "$work/timing.txt" || {
      echo "run.sh: sinter-post failed (exit $?) on the $order series:" >&2; cat "$work/timing.txt" >&2; exit 1; }
    for step in "${steps[@]}"; do
      a="" b=""
      read -r a b < <(awk -v s="$step" 'index($0, "  " s " ") == 1 {print $(NF - 1), $NF}' "$work/timing.txt") || true
      [[ $a =~ ^[0-9.]+$ && $b =~ ^[0-9.]+$ ]] ||
        { echo "run.sh: no times of '$step' in sinter-post's --timing output ($work/timing.txt):" >&2; cat "$work/timing.txt" >&2; exit 1; }
      first[$step]+="$a " later[$step]+="$b "
    done
  done

  local cat_time f l mbs parse parse1 reference1 analysis analysis1
  cat_time=$(median <<< "$cat_samples")
  local files_label=""
  if ((gzip)); then files_label=", one gzip file per frame"; fi
  printf 'sinter-post benchmark, %s order%s: %d particles, %d frames of %.0f MB, median of %d runs, %d cores, load %s -> %s\n' \
    "$order" "$files_label" "$particles" "$frames" "$per_frame_mb" "$reps" "$(nproc)" "$load_start" "$(cut -d' ' -f1-3 /proc/loadavg)"
  printf '  %-26s %12s %14s %10s\n' "seconds per frame" "first frame" "later frames" "MB/s"
  printf '  %-26s %12s %14.4f %10.0f\n' "$reader FILE > /dev/null" "" "$cat_time" \
    "$(awk -v m="$per_frame_mb" -v t="$cat_time" 'BEGIN {print m / t}')"
  for step in "${steps[@]}"; do
    f=$(median <<< "${first[$step]}") l=$(median <<< "${later[$step]}")
    mbs=""
    [[ $step == read+parse ]] && mbs=$(awk -v m="$per_frame_mb" -v t="$l" 'BEGIN {printf "%.0f", m / t}') parse=$l parse1=$f
    [[ $step == "reference pairs" ]] && reference1=$f
    [[ $step == analysis* ]] && analysis=$l analysis1=$f
    printf '  %-26s %12.4f %14.4f %10s\n' "$step" "$f" "$l" "$mbs"
  done
  awk -v c="$cat_time" -v p="$parse" -v a="$analysis" -v p1="$parse1" -v r1="$reference1" -v a1="$analysis1" -v n="$frames" 'BEGIN {
    # The goals per frame of the series: its times over its frames, the reference set-up of the first frame
    # (once per series) included; the later frames and the first one are also given alone.
    printf "  series of %d frames: parse speed / raw read speed = %.3f (goal >= 0.333)\n", n, c * n / (p1 + (n - 1) * p)
    printf "  series of %d frames: analysis / parse = %.3f (goal <= 1)\n", n, (r1 + a1 + (n - 1) * a) / (p1 + (n - 1) * p)
    printf "  later frames: parse speed / raw read speed = %.3f (goal >= 0.333)\n", c / p
    printf "  later frames: analysis time / parse time   = %.3f (goal <= 1)\n", a / p
    printf "  first frame alone: (reference pairs + analysis) / parse time = %.3f (the set-up is once per series)\n", (r1 + a1) / p1
    # The series length from which the whole run analyses no slower than it parses, with these times.
    if (r1 + a1 <= p1) printf "  whole series: analysis <= parse from 1 frame on\n"
    else if (a < p) printf "  whole series: analysis <= parse from %d frames on\n", 1 + int((r1 + a1 - p1) / (p - a) + 0.999999)
    else printf "  whole series: analysis > parse at any length\n" }'
}

for order in "${orders[@]}"; do
  measure "$order"
done
