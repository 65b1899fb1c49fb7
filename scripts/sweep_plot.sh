#!/usr/bin/env bash
# PNGs of one figure from its sweep CSV (label,step,time,n,densification,variance,theta_mean_deg,...):
#   scripts/sweep_plot.sh FIGURE CSV PREFIX REGIME   ->  PREFIX_<y>_vs_<x>.png
# Which axes: the paper's (Fig. 3 theta-densification; 4, 5, 7, 9, 11-13 variance-densification;
# 6 variance-time; 8 densification-time; 10 theta-densification). Uses gnuplot (pngcairo or png).
set -euo pipefail
fig=$1 csv=$2 prefix=$3 regime=$4
command -v gnuplot > /dev/null || { echo "sweep_plot.sh: gnuplot not installed, no PNG" >&2; exit 0; }
[[ $(wc -l < "$csv") -gt 1 ]] || { echo "sweep_plot.sh: $csv has no data" >&2; exit 0; }
case $fig in
  fig3) plots="theta_mean_deg:densification" ;;
  fig5) plots="variance:densification variance:time" ;;
  fig8) plots="densification:time" ;;
  fig9) plots="variance:densification theta_mean_deg:densification" ;;
  *) plots="variance:densification" ;;
esac
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
column() { head -1 "$csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
mapfile -t labels < <(awk -F, 'NR > 1 && !seen[$1]++ { print $1 }' "$csv")
term="pngcairo size 900,600"; gnuplot -e "set terminal pngcairo" 2> /dev/null || term="png size 900,600"
for p in $plots; do
  y=${p%%:*} x=${p##*:}; cx=$(column "$x"); cy=$(column "$y")
  png=${prefix}_${y}_vs_${x}.png
  cmd="set terminal $term; set output '$png'; set datafile separator ','; set key outside right; set grid;"
  unit=""; [[ $x == time ]] && unit=" [s]"
  cmd+="set termoption noenhanced; set title '$fig ($regime): $y vs $x'; set xlabel '$x$unit'; set ylabel '$y';"
  cmd+="plot"
  i=0
  for l in "${labels[@]}"; do
    i=$((i + 1)); awk -F, -v l="$l" '$1 == l' "$csv" > "$tmp/$i.csv"
    cmd+=" '$tmp/$i.csv' using $cx:$cy with linespoints pt 7 ps 0.5 title '$l',"
  done
  gnuplot -e "${cmd%,}" && echo "$png"
done
