#!/usr/bin/env bash
# logged_times.sh DENSIFICATION_CSV POST_CSV: replaces the time column of sinter-post's POST_CSV by the
# simulated times the run logged at the same steps (DENSIFICATION_CSV: step,time,...). With an adaptive
# time step (fix sinter/adapt) step x dt is not the simulated time; a frame without a logged time (none
# expected) gets an empty time, step 0 the time 0.
set -euo pipefail
log=$1 post=$2
awk -F, -v OFS=, 'NR == FNR { if (FNR > 1) t[$1] = $2; next }
  FNR == 1 { print; next } { $2 = ($1 in t) ? t[$1] : ($1 == 0 ? 0 : ""); print }' \
  "$log" "$post" > "$post.tmp" && mv "$post.tmp" "$post"
