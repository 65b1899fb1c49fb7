#!/usr/bin/env bash
# A case on 1 and on 2 MPI ranks gives the same answers: one reduced System-1 packing (150 spheres, 62 %),
# sintered from the saved packing to (D - D0)/D0 = 0.03 serially and with mpirun -np 2, with the per-contact
# implicit dashpot (the case default) and with fix sinter/implicit in the massless limit (beta = 1). The
# densification curves must agree (relative 1e-9 for the dashpot: round-off of the summation order; 1e-6 for
# the solver: its conjugate-gradient tolerance 1e-8 over the steps), and so must sinter-post's variance and
# coordination of the dumps, when sinter-post is given.
#   ranks_case.sh LIGGGHTS CASES_DIR WORK_DIR [SINTER_POST]
set -euo pipefail
liggghts=$1 cases=$2 work=$3 post=${4:-}
rm -rf "$work" && mkdir -p "$work" && cd "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fail() { echo "FAIL: $*" >&2; exit 1; }
common=(-in "$cases/system1/in.system1" -var cases "$cases" -var natoms 150 -var fraction 0.62
  -var packfile "$work/pack.restart")
stdbuf -oL "$liggghts" "${common[@]}" -var stage pack -var out "$work/pack" -log "$work/pack.log" \
  > "$work/pack.screen" 2>&1 || { tail -20 "$work/pack.screen"; fail "packing failed"; }

# same CSV_A CSV_B TOLERANCE COLUMN...: every row's named columns agree to TOLERANCE relative (to 1e-5 at least).
same() {
  awk -F, -v tol="$3" -v cols="$4" '
    FNR == 1 { for (k = 1; k <= NF; ++k) index_of[$k] = k; next }
    NR == FNR { a[FNR] = $0; rows_a++; next }
    { rows++; split(a[FNR], x, ","); n = split(cols, names, " ")
      for (c = 1; c <= n; ++c) { k = index_of[names[c]]; d = x[k] - $k; if (d < 0) d = -d
        s = (x[k] < 0 ? -x[k] : x[k]); if (s < 1e-5) s = 1e-5 # (step 0: densification ~1e-14, round-off)
        if (d / s > worst) worst = d / s } }
    END { printf "%d and %d rows, largest relative difference %.3g (tolerance %g)\n", rows_a, rows, worst, tol
          exit !(rows > 2 && rows == rows_a && worst <= tol) }' "$1" "$2"
}

for integrator in implicit quasistatic; do
  args=(-var stage sinter -var endDensification 0.03 -var checkEvery 20 -var vtkEvery 100000 -var maxSteps 20000)
  tol=1e-9
  if [[ $integrator == quasistatic ]]; then args+=(-var integrator quasistatic -var beta 1 -var dt 64); tol=1e-6; fi
  for ranks in 1 2; do
    out=$work/$integrator.$ranks
    launcher=()
    ((ranks > 1)) && launcher=(mpirun -np "$ranks")
    stdbuf -oL "${launcher[@]}" "$liggghts" "${common[@]}" "${args[@]}" -var out "$out" -log "$out.log" \
      > "$out.screen" 2>&1 || { tail -20 "$out.screen"; fail "$integrator on $ranks ranks failed"; }
  done
  echo -n "$integrator, densification: "
  same "$work/$integrator.1/densification.csv" "$work/$integrator.2/densification.csv" "$tol" "time densification" ||
    fail "$integrator: 1 and 2 ranks differ in densification"
  if [[ -n $post ]]; then
    for ranks in 1 2; do "$post" --csv "$work/$integrator.$ranks.post.csv" "$work/$integrator.$ranks/sinter.dump" > /dev/null; done
    echo -n "$integrator, sinter-post: "
    same "$work/$integrator.1.post.csv" "$work/$integrator.2.post.csv" "$tol" "densification variance coordination_mean" ||
      fail "$integrator: 1 and 2 ranks differ in sinter-post's measures"
  fi
done
echo "PASS"
