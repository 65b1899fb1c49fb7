#!/usr/bin/env bash
# logged_times.sh LOG_CSV POST_CSV: replaces the time column of sinter-post's POST_CSV by the simulated
# times the run logged at the same steps (LOG_CSV: step,time,..., e.g. the case's densification.csv). With
# an adaptive time step (fix sinter/adapt) step x dt is not the simulated time; a frame without a logged
# time gets an empty time (said on standard error), step 0 the time 0. Both headers are checked first, so
# that swapped arguments change nothing.
set -euo pipefail
(($# == 2)) || { echo "usage: logged_times.sh LOG_CSV POST_CSV" >&2; exit 2; }
log=$1 post=$2
post_header="step,time,n,densification,variance,theta_mean_deg,coordination_mean"
for file in "$log" "$post"; do [[ -f $file ]] || { echo "logged_times.sh: $file: no such file" >&2; exit 1; }; done
[[ $(head -n 1 "$log") == step,time* ]] ||
  { echo "logged_times.sh: $log: not a log of steps and times (its header is '$(head -n 1 "$log" | cut -c1-80)', expected step,time,...)" >&2; exit 1; }
[[ $(head -n 1 "$post") == "$post_header" ]] ||
  { echo "logged_times.sh: $post: not a sinter-post CSV (its header is '$(head -n 1 "$post" | cut -c1-80)', expected '$post_header')" >&2; exit 1; }
awk -F, -v OFS=, -v name="$post" 'NR == FNR { if (FNR > 1) t[$1] = $2; next }
  FNR == 1 { print; next }
  { if ($1 in t) $2 = t[$1]; else if ($1 == 0) $2 = 0; else { $2 = ""; missing++ }; print }
  END { if (missing) printf "logged_times.sh: %s: %d frames have no logged time (left empty)\n", name, missing > "/dev/stderr" }' \
  "$log" "$post" > "$post.tmp" && mv "$post.tmp" "$post"
