#!/usr/bin/env bash
# The figure sweep end to end in its small mode: scripts/sweep.sh --quick fig11 (three 150-sphere packings,
# 40 um, to (D - D0)/D0 = 0.10) in the massless regime (fix sinter/implicit + fix sinter/adapt), then checks
# that every run finished, that post.csv's time column is the simulated time of the run's log (adaptive time
# step), and that the mean over the packings (scripts/packing_mean.py) was written and lies between the curves.
#   sweep_quick.sh LIGGGHTS SINTER_POST REPOSITORY WORK_DIR
set -euo pipefail
liggghts=$1 post=$2 repo=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
LIGGGHTS_SINTER=$liggghts SINTER_POST=$post "$repo/scripts/sweep.sh" --quick fig11 --regimes massless --jobs 1 \
  --results "$work" > "$work/sweep.log" 2>&1 || { cat "$work/sweep.log"; fail "sweep.sh exited with $?"; }
res=$work/quick
runs=("$res"/runs/massless/*)
((${#runs[@]} == 3)) || fail "expected 3 runs, found ${#runs[@]}"
for run in "${runs[@]}"; do
  [[ -s $run/summary.txt && -s $run/post.csv ]] || fail "$run did not finish ($(cat "$run/FAILED" 2> /dev/null))"
  # the last post.csv time equals the simulated time of the summary, and times increase
  awk -F, -v t="$(tr ' ' '\n' < "$run/summary.txt" | sed -n 's/^time=//p')" \
    'NR > 1 { if ($2 == "" || (NR > 2 && $2 <= last)) bad = 1; last = $2 }
     END { e = last / t - 1; if (e < 0) e = -e; if (e > 1e-6) bad = 1; exit bad }' "$run/post.csv" \
    || fail "$run/post.csv: time column is not the simulated time"
done
mean=$res/fig11/massless-mean/packings.csv
[[ -s $mean && -s $res/fig11/massless-mean/packings_sd.csv ]] || fail "no mean over the packings ($mean)"
if command -v gnuplot > /dev/null; then
  [[ -s $res/fig11/massless-mean/variance_vs_densification.png ]] || fail "no plot of the mean"
fi
# at densification 0.05 the mean variance lies between the smallest and largest of the three curves
python3 - "$mean" "${runs[@]/%//post.csv}" <<'PY' || fail "mean over packings outside the curves"
import csv, sys
def at(path, d):
    rows = [r for r in csv.DictReader(open(path))]
    for a, b in zip(rows, rows[1:]):
        da, db = float(a["densification"]), float(b["densification"])
        if da <= d <= db:
            w = (d - da) / (db - da)
            return float(a["variance"]) + w * (float(b["variance"]) - float(a["variance"]))
    raise SystemExit(f"{path}: densification {d} not reached")
m = at(sys.argv[1], 0.05); v = [at(p, 0.05) for p in sys.argv[2:]]
print(f"mean variance at 0.05: {m:.5f}, curves {min(v):.5f} .. {max(v):.5f}")
sys.exit(not (min(v) - 1e-9 <= m <= max(v) + 1e-9 and abs(m - sum(v) / 3) < 1e-6))
PY
echo "PASS"
