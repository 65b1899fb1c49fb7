#!/usr/bin/env bash
# Contact-model benchmarks of the sintering law (issue 5, part 5). Prints Markdown tables.
#
#   bash bench/liggghts/run.sh [--quick] [--reps N] [--parts "1 2 3 4"] [--out DIR]
#
#   part 1: cost per contact-step of `model sintering tangential sintering` against the built-in
#           `model hertz tangential history` on the same periodic lattice (3 n^3 permanent contacts), with
#           build/bin/liggghts-sinter for both, and with the stock /usr/bin/liggghts (+ LD_PRELOAD plugin).
#   part 2: 1 against 2 MPI ranks on ~1e5 spheres (n = 46), both laws.
#   part 3: memory per particle: peak RSS (/usr/bin/time -v) of two sizes, difference / particles.
#   part 4: cost of each optional ingredient (tangential, rotation, temperature schedule,
#           stability check, implicit/explicit dashpot).
# Every configuration of a part is run once per repetition, interleaved (a, b, c, a, b, c, ...), so that
# the per-repetition ratios compare runs made under the same machine load; tables give medians over the
# repetitions (default 7) of the times and of those ratios. An "A/A control" row reruns one configuration
# against itself: its ratio shows the noise of the machine at the time. Times are LIGGGHTS' own "Loop time" and "Pair time" of
# the timed run (after a 20-step warm-up run in the same process).
# --quick: smaller packings, fewer steps, 3 repetitions unless --reps is given (a smoke test of the
# script, ~1-2 min). --parts: any of 1-4, each once, separated by spaces.
# Logs and records.tsv go to --out (default results/bench-liggghts/<date>), never into the repository;
# with parts 1 or 2 its path must not contain a space or ':' (LD_PRELOAD of the plugin copy in it).
# Exit status 1 if any run failed (the tables leave it out and count it in "ok runs"), 2 for bad options.
# Environment: LIGGGHTS_SINTER (default build/bin/liggghts-sinter), SINTER_PLUGIN
# (build/bin/libliggghts_sintering.so), LIGGGHTS (/usr/bin/liggghts).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
exe=${LIGGGHTS_SINTER:-$root/build/bin/liggghts-sinter}
plugin=${SINTER_PLUGIN:-$root/build/bin/libliggghts_sintering.so}
stock=${LIGGGHTS:-/usr/bin/liggghts}
reps=7 reps_given="" quick=0 parts="1 2 3 4" out=""
die() { echo "run.sh: $*" >&2; exit 2; }
while (($#)); do
  case $1 in
    --quick) quick=1 ;;
    --reps|--parts|--out)
      (($# >= 2)) && [[ $2 != --* ]] || die "$1 needs a value ($1 $(case $1 in --reps) echo N ;; --parts) echo '"1 2 3 4"' ;; *) echo DIR ;; esac)); see --help"
      case $1 in
        --reps) [[ $2 =~ ^[1-9][0-9]*$ ]] || die "--reps '$2': the number of repetitions must be a whole number >= 1"
                reps_given=$2 ;;
        --parts) parts=$2 ;;
        --out) [[ -n $2 ]] || die "--out '': needs a directory"; out=$2 ;;
      esac
      shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 0 ;;
    *) die "unknown option '$1' (accepted: --quick, --reps N, --parts LIST, --out DIR, --help)" ;;
  esac
  shift
done
# --quick sets 3 repetitions unless --reps is given (in either order).
if [[ -n $reps_given ]]; then reps=$reps_given; elif ((quick)); then reps=3; fi
# The parts: each of 1-4 at most once (a part named twice would mix two runs' repetitions in one table).
seen=" "
for part in $parts; do
  [[ $part == [1-4] ]] || die "--parts '$parts': unknown part '$part' (accepted: 1, 2, 3, 4, separated by spaces)"
  [[ $seen != *" $part "* ]] || die "--parts '$parts': part $part named twice"
  seen+="$part "
done
[[ $seen != " " ]] || die "--parts '$parts': no part (accepted: 1, 2, 3, 4, separated by spaces)"
out=${out:-$root/results/bench-liggghts/$(date +%Y%m%d-%H%M%S)}
# LD_PRELOAD splits its list at spaces and colons: the plugin copy in OUT/bin must have a path without them.
if [[ $parts == *[12]* && $out =~ [[:space:]:] ]]; then
  die "--out '$out': parts 1 and 2 preload the plugin from OUT/bin, and LD_PRELOAD cannot take a path with a space or ':' (choose another directory, or --parts without 1 and 2)"
fi
# The programs (the plugin and the stock LIGGGHTS only for parts 1 and 2), before anything is written.
[[ -x $exe ]] || { echo "run.sh: no liggghts-sinter at $exe (build first, or set LIGGGHTS_SINTER)" >&2; exit 1; }
if [[ $parts == *[12]* ]]; then
  [[ -f $plugin ]] || { echo "run.sh: no plugin at $plugin (build first, or set SINTER_PLUGIN)" >&2; exit 1; }
  [[ -x $stock ]] || { echo "run.sh: no stock LIGGGHTS at $stock (set LIGGGHTS)" >&2; exit 1; }
fi
mkdir -p "$out/logs"
records=$out/records.tsv commands=$out/commands.txt
: >"$records"
: >"$commands"
: >"$out/load.txt"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Benchmark private copies: the build directory is shared, and a rebuild during the run must not
# change the code under test.
mkdir -p "$out/bin"
cp "$exe" "$out/bin/liggghts-sinter"
[[ ! -f $plugin ]] || cp "$plugin" "$out/bin/libliggghts_sintering.so"
{
  echo "liggghts-sinter: $exe, sha256 $(sha256sum "$exe" | cut -c1-16), built $(date -u -r "$exe" '+%F %T UTC')"
  [[ ! -f $plugin ]] || echo "plugin: $plugin, sha256 $(sha256sum "$plugin" | cut -c1-16)"
  echo "stock: $stock ($(dpkg-query -W -f='${Package} ${Version}' liggghts 2>/dev/null || echo unknown))"
  echo "repository: $(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)"
} | tee "$out/binaries.txt" >&2
exe=$out/bin/liggghts-sinter plugin=$out/bin/libliggghts_sintering.so

if ((quick)); then
  p1_sizes=("10 200")          # "n steps"
  p2_size="30 50"
  p3_sizes=(10 20)
  p4_size="10 200"
else
  p1_sizes=("10 1000" "22 200")
  p2_size="46 100"
  p3_sizes=(20 40)
  p4_size="22 200"
fi

# bench PART N STEPS CONFIG REF REP RANKS LAUNCHER [-var name value ...]
# LAUNCHER: exe (liggghts-sinter), plugin (stock liggghts + LD_PRELOAD), stock (stock liggghts), each
# optionally with "+time" (under /usr/bin/time -v) or "+mpi" (under mpirun -np RANKS).
bench() {
  local part=$1 n=$2 steps=$3 config=$4 ref=$5 rep=$6 ranks=$7 launcher=$8
  shift 8
  local tag log timefile="" cmd=()
  tag=$(echo "p$part-n$n-$config-r$rep" | tr -c 'A-Za-z0-9._\n-' '_')
  log=$out/logs/$tag.log
  case $launcher in
    *+time*) timefile=$out/logs/$tag.time; cmd+=(/usr/bin/time -v -o "$timefile") ;;
  esac
  case $launcher in
    *+mpi*) cmd+=(mpirun -np "$ranks") ;;
  esac
  case $launcher in
    exe*) cmd+=("$exe") ;;
    plugin*)
      if [[ $launcher == *+mpi* ]]; then cmd+=(-x LD_PRELOAD="$plugin" "$stock"); else cmd=(env LD_PRELOAD="$plugin" "${cmd[@]}" "$stock"); fi ;;
    stock*) cmd+=("$stock") ;;
  esac
  cmd+=(-in "$here/in.bench" -log none -echo none -var cases "$root/cases" -var here "$here"
        -var n "$n" -var steps "$steps" "$@")
  ((rep == 1)) && echo "part $part, $config: $(printf '%q ' stdbuf -oL "${cmd[@]}")" >>"$commands"
  rm -f "$log" ${timefile:+"$timefile"}
  stdbuf -oL "${cmd[@]}" >"$log" 2>&1 || true
  local fields
  fields=$(python3 "$here/summarise.py" parse "$log" "$steps" ${timefile:+"$timefile"})
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$part" "$n" "$config" "$ref" "$rep" "$ranks" \
    "$(cut -f1 <<<"$fields")" "$steps" "$(cut -f2- <<<"$fields")" "$log" >>"$records"
  [[ $(cut -f9 <<<"$fields") == ok ]] || { echo "run.sh: FAILED $config (part $part, rep $rep), see $log" >&2; failed=$((failed + 1)); }
}
failed=0
loadavg() { echo "load average ($1): $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/load.txt" >&2; }

sinter=(-var model sintering)
hertz=(-var model hertz)
for part in $parts; do
  loadavg "part $part start"
  case $part in
    1)
      for size in "${p1_sizes[@]}"; do
        read -r n steps <<<"$size"
        for ((rep = 1; rep <= reps; rep++)); do
          bench 1 "$n" "$steps" "hertz/history (liggghts-sinter)" - "$rep" 1 exe "${hertz[@]}"
          bench 1 "$n" "$steps" "sintering (liggghts-sinter)" "hertz/history (liggghts-sinter)" "$rep" 1 exe "${sinter[@]}"
          bench 1 "$n" "$steps" "hertz/history (stock liggghts)" "hertz/history (liggghts-sinter)" "$rep" 1 stock "${hertz[@]}"
          bench 1 "$n" "$steps" "sintering (stock liggghts + plugin)" "hertz/history (stock liggghts)" "$rep" 1 plugin "${sinter[@]}"
          bench 1 "$n" "$steps" "A/A control: sintering (liggghts-sinter) again" "sintering (liggghts-sinter)" "$rep" 1 exe "${sinter[@]}"
        done
      done ;;
    2)
      read -r n steps <<<"$p2_size"
      for ((rep = 1; rep <= reps; rep++)); do
        for model in sintering hertz; do
          label=$model; [[ $model == hertz ]] && label=hertz/history
          bench 2 "$n" "$steps" "$label, 1 rank" - "$rep" 1 exe+mpi -var model $model
          bench 2 "$n" "$steps" "$label, 2 ranks" "$label, 1 rank" "$rep" 2 exe+mpi -var model $model
        done
        bench 2 "$n" "$steps" "sintering, 2 ranks (stock liggghts + plugin)" "sintering, 1 rank" "$rep" 2 plugin+mpi "${sinter[@]}"
      done ;;
    3)
      for ((rep = 1; rep <= reps; rep++)); do
        for n in "${p3_sizes[@]}"; do
          bench 3 "$n" 10 "hertz/history" - "$rep" 1 exe+time "${hertz[@]}"
          bench 3 "$n" 10 "sintering" - "$rep" 1 exe+time "${sinter[@]}"
          bench 3 "$n" 10 "sintering, tangential off" - "$rep" 1 exe+time "${sinter[@]}" -var tangential off
        done
      done ;;
    4)
      read -r n steps <<<"$p4_size"
      base="sintering (all defaults)"
      imp18="implicit, beta 1e18"
      exp18="explicit, stabilityCheck on, beta 1e18"
      for ((rep = 1; rep <= reps; rep++)); do
        bench 4 "$n" "$steps" "hertz/history" - "$rep" 1 exe "${hertz[@]}"
        bench 4 "$n" "$steps" "$base" "hertz/history" "$rep" 1 exe "${sinter[@]}"
        bench 4 "$n" "$steps" "A/A control: $base again" "$base" "$rep" 1 exe "${sinter[@]}"
        bench 4 "$n" "$steps" "tangential off" "$base" "$rep" 1 exe "${sinter[@]}" -var tangential off
        bench 4 "$n" "$steps" "fix nve (rotation not integrated)" "$base" "$rep" 1 exe "${sinter[@]}" -var integrator nve
        bench 4 "$n" "$steps" "tangential off + fix nve" "$base" "$rep" 1 exe "${sinter[@]}" -var tangential off -var integrator nve
        bench 4 "$n" "$steps" "temperature variable" "$base" "$rep" 1 exe "${sinter[@]}" -var schedule variable
        bench 4 "$n" "$steps" "$imp18" "$base" "$rep" 1 exe "${sinter[@]}" -var beta 1e18
        bench 4 "$n" "$steps" "$exp18" "$imp18" "$rep" 1 exe "${sinter[@]}" -var beta 1e18 -var dashpot off
        bench 4 "$n" "$steps" "explicit, stabilityCheck off, beta 1e18" "$exp18" "$rep" 1 exe "${sinter[@]}" -var beta 1e18 -var dashpot off -var check off
      done ;;
  esac
  loadavg "part $part end"
done

{
  echo "Date: $(date -u '+%Y-%m-%d %H:%M UTC'); machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'); $reps repetitions (medians)."
  echo
  sed 's/^/    /' "$out/binaries.txt" "$out/load.txt"
  echo
  python3 "$here/summarise.py" table "$records"
} | tee "$out/summary.md"
echo "(logs, records.tsv, commands.txt in $out)" >&2
if ((failed)); then
  echo "run.sh: $failed run(s) FAILED (left out of the medians and ratios; 'ok runs' in the tables)" >&2
  exit 1
fi
