#!/usr/bin/env bash
# Pictures: postprocess/plot turns CSVs into the four PNG figures; postprocess/render draws a .vtp frame.
#   test_pictures.sh plot|render SINTER_POST SINTER_POST_GEN POSTPROCESS_DIR WORK_DIR
# Exit 77 (ctest: skipped) when the renderer's ParaView Python modules are not installed.
set -euo pipefail
what=$1 post=$2 gen=$3 scripts=$4 work=$5
rm -rf "$work" && mkdir -p "$work" && cd "$work"

# A valid PNG: the 8-byte signature, an IHDR chunk with nonzero width and height, more than 2 kB.
check_png() {
  local file=$1 signature width height
  [[ -s $file ]] || { echo "FAIL: $file missing or empty"; exit 1; }
  signature=$(od -An -tx1 -N8 "$file" | tr -d ' \n')
  [[ $signature == 89504e470d0a1a0a ]] || { echo "FAIL: $file is not a PNG (signature $signature)"; exit 1; }
  [[ $(od -An -c -j12 -N4 "$file" | tr -d ' \n') == IHDR ]] || { echo "FAIL: $file has no IHDR"; exit 1; }
  width=$(od -An -tu1 -j16 -N4 "$file" | awk '{print $1*16777216 + $2*65536 + $3*256 + $4}')
  height=$(od -An -tu1 -j20 -N4 "$file" | awk '{print $1*16777216 + $2*65536 + $3*256 + $4}')
  ((width > 0 && height > 0)) || { echo "FAIL: $file is ${width}x$height"; exit 1; }
  (($(stat -c %s "$file") > 2048)) || { echo "FAIL: $file is suspiciously small"; exit 1; }
  echo "ok: $file ${width}x$height, $(stat -c %s "$file") bytes"
}

"$gen" 1000 6 slow.dump 0.99
case $what in
  plot)
    "$gen" 1000 6 fast.dump 0.97
    "$post" slow.dump --csv slow.csv --dt 1e-3
    "$post" fast.dump --csv fast.csv --dt 1e-3
    "$scripts/plot" -o figures "shrink 1 %=slow.csv" fast.csv
    for f in variance_vs_densification theta_vs_densification densification_vs_time variance_vs_time; do
      check_png "figures/$f.png"
    done
    # A single frame (theta undefined: nothing moved yet): four figures all the same, the empty one
    # said on standard error.
    "$post" slow.dump --csv all.csv
    head -n 2 all.csv > first.csv
    "$scripts/plot" -o single first.csv 2> single.txt || { echo "FAIL: plot of one frame: $(cat single.txt)"; exit 1; }
    for f in variance_vs_densification theta_vs_densification densification_vs_time variance_vs_time; do
      check_png "single/$f.png"
    done
    grep -q "theta_vs_densification.png: no points (no row has both densification and theta_mean_deg)" single.txt ||
      { echo "FAIL: message: $(cat single.txt)"; exit 1; }
    # errors: a file that is not a sinter-post CSV
    echo "a,b" > other.csv
    if "$scripts/plot" -o figures other.csv 2> err.txt; then echo "FAIL: plot accepted other.csv"; exit 1; fi
    grep -q "not a sinter-post CSV" err.txt || { echo "FAIL: message: $(cat err.txt)"; exit 1; }
    # Labels and titles are text, not gnuplot syntax: no command substitution, no backslash escapes
    # (a trailing one had broken the plot command); a label may hold '='; an -o path with a quote and a
    # file named like a gnuplot pipe ('<...') are taken as names.
    cp slow.csv '<slow.csv'
    "$scripts/plot" -o "it's figures" --title 'T `touch touched` \' 'a_b^c `touch touched`=slow.csv' \
      'ends in \=fast.csv' 'R = 22 um=<slow.csv' 2> err.txt || { echo "FAIL: plot of odd labels: $(cat err.txt)"; exit 1; }
    [[ ! -e touched && ! -e it ]] || { echo "FAIL: a label ran a command, or the -o path was cut"; exit 1; }
    check_png "it's figures/variance_vs_densification.png"
    # expect_error MESSAGE ARGS...: plot fails, saying MESSAGE
    expect_error() {
      local message=$1
      shift
      if "$scripts/plot" "$@" 2> err.txt; then echo "FAIL: plot $* succeeded"; exit 1; fi
      grep -qF -- "$message" err.txt || { echo "FAIL: plot $*: $(cat err.txt), expected '$message'"; exit 1; }
    }
    cat slow.csv fast.csv > joined.csv
    expect_error "joined.csv:8: a second header line (files joined together?)" -o bad joined.csv
    { head -n 3 slow.csv; sed -n 2p slow.csv; } > back.csv
    expect_error "back.csv:4: step 0 after step 1000: the steps must rise" -o bad back.csv
    awk -F, 'BEGIN { OFS = "," } NR > 1 { $6 = "nan" } 1' slow.csv > nan.csv
    expect_error "nan.csv:2: field 6 is not a number" -o bad nan.csv
    expect_error "'=slow.csv': LABEL=FILE needs a label" -o bad =slow.csv
    expect_error "-o needs a directory, not the option '--title'" -o --title x slow.csv
    [[ ! -e bad ]] || { echo "FAIL: a refused plot made its directory"; exit 1; }
    # Files without times next to files with times: the time axes show steps for all, said so; a file
    # without rows next to others is left out, said so.
    "$post" slow.dump --csv untimed.csv
    head -n 1 slow.csv > empty.csv
    "$scripts/plot" -o mixed slow.csv untimed.csv empty.csv 2> err.txt
    grep -qF "the time axes show steps: no times in untimed.csv" err.txt && grep -qF "empty.csv: no rows, left out" err.txt ||
      { echo "FAIL: mixed files: $(cat err.txt)"; exit 1; }
    # A gnuplot that fails leaves the earlier figures as they were.
    mkdir -p fakebin && printf '#!/bin/sh\ncat > /dev/null; echo "gnuplot: broken" >&2; exit 1\n' > fakebin/gnuplot && chmod +x fakebin/gnuplot
    cp figures/variance_vs_densification.png before.png
    if PATH=$PWD/fakebin:$PATH "$scripts/plot" -o figures slow.csv 2> err.txt; then echo "FAIL: plot with a failing gnuplot succeeded"; exit 1; fi
    grep -qF "no figure in figures was changed" err.txt && cmp -s before.png figures/variance_vs_densification.png &&
      [[ -z $(ls -A figures | grep -v '^[a-z_]*\.png$') ]] || { echo "FAIL: a failing gnuplot changed figures: $(cat err.txt)"; exit 1; }
    ;;
  render)
    prefix=${SINTER_PARAVIEW:-/opt/sinter-paraview}
    if ! command -v pvbatch > /dev/null || [[ ! -d $prefix/usr/lib/python3/dist-packages/paraview ]]; then
      echo "skipped: ParaView Python modules missing, run scripts/install-paraview.sh"
      exit 77
    fi
    "$post" slow.dump --vtk frames --csv /dev/null
    grep -q 'file="sinter_5000.vtp"' frames/sinter.pvd || { echo "FAIL: pvd lacks the last frame"; exit 1; }
    "$scripts/render" frames/sinter_5000.vtp frame.png --size 640x480
    check_png frame.png
    "$scripts/render" frames/sinter_5000.vtp theta.png --array theta_deg --size 320x240
    check_png theta.png
    # errors: they name the file, the array or the option, and what there is
    expect_failure() { # MESSAGE ARGS...
      local message=$1
      shift
      if "$scripts/render" "$@" > err.txt 2>&1; then echo "FAIL: render $* succeeded"; exit 1; fi
      grep -qF "$message" err.txt || { echo "FAIL: render $*: $(cat err.txt)"; exit 1; }
    }
    expect_failure "render_frame: missing.vtp: no such file" missing.vtp out.png
    expect_failure "has no point array 'mass' (it has: coordination, displacement, distance_change, id, radius, theta_deg, type;" frames/sinter_5000.vtp out.png --array mass
    expect_failure "render_frame: --size: '640' is not WIDTHxHEIGHT in pixels" frames/sinter_5000.vtp out.png --size 640
    ;;
esac
