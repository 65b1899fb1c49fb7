#!/usr/bin/env bash
# postprocess/render on bad input and awkward frames (found by adversarial testing): each refused with a
# message naming the argument, the value and what is accepted, with a non-zero status and no traceback;
# the pictures it does draw show the spheres.
#   test_render_errors.sh SINTER_POST SINTER_POST_GEN POSTPROCESS_DIR WORK_DIR
# Exit 77 (ctest: skipped) when the renderer's ParaView Python modules are not installed.
set -euo pipefail
post=$1 gen=$2 scripts=$3 work=$4
prefix=${SINTER_PARAVIEW:-/opt/sinter-paraview}
site=$prefix/usr/lib/python3/dist-packages
if ! command -v pvbatch > /dev/null || [[ ! -d $site/paraview ]]; then
  echo "skipped: ParaView Python modules missing, run scripts/install-paraview.sh"
  exit 77
fi
rm -rf "$work" && mkdir -p "$work" && cd "$work"

"$gen" 1000 6 many.dump > /dev/null
"$post" many.dump --vtk frames --csv /dev/null --dt 1e-7
"$gen" 1 2 one.dump > /dev/null
"$post" one.dump --vtk one --csv /dev/null
first=frames/sinter_0.vtp last=frames/sinter_5000.vtp

expect_failure() { # MESSAGE ARGS...: render fails, says MESSAGE, shows no traceback, writes no out.png
  local message=$1
  shift
  if "$scripts/render" "$@" > err.txt 2>&1; then echo "FAIL: render $* succeeded"; exit 1; fi
  grep -qF -- "$message" err.txt || { echo "FAIL: render $*: $(cat err.txt)"; exit 1; }
  if grep -q Traceback err.txt; then echo "FAIL: render $*: a traceback: $(cat err.txt)"; exit 1; fi
  [[ ! -e out.png ]] || { echo "FAIL: render $* wrote out.png"; exit 1; }
  echo "ok: render $*: $message"
}
# The fraction of pixels that are not white (the background) in a PNG, read with VTK's PNG reader.
coloured() {
  PYTHONPATH=$site python3 -c '
import sys
from vtkmodules.vtkIOImage import vtkPNGReader
r = vtkPNGReader(); r.SetFileName(sys.argv[1]); r.Update()
a = r.GetOutput().GetPointData().GetScalars()
n = a.GetNumberOfTuples()
print("%.3f" % (sum(1 for i in range(n) if min(a.GetTuple(i)[:3]) < 240) / n))' "$1"
}

# The output: a .png in a directory that exists, checked before rendering; a failed write is an error.
expect_failure "render_frame: output 'nodir/out.png': its directory 'nodir' does not exist" $last nodir/out.png
expect_failure "render_frame: output 'picture' does not end in .png (accepted: a PNG file name" $last picture
expect_failure "render_frame: output 'out.csv' does not end in .png" $last out.csv
mkdir dir.png
expect_failure "render_frame: output 'dir.png' is a directory" $last dir.png
[[ -d dir.png ]] || { echo "FAIL: dir.png removed"; exit 1; }
# /proc takes no new files: as root the write itself fails (VTK had said "Unable to open file", status 0)
expect_failure "/proc/out.png" $last /proc/out.png
grep -qE "render_frame: /proc/out.png: could not be written|its directory '/proc' is not writable" err.txt ||
  { echo "FAIL: /proc/out.png: $(cat err.txt)"; exit 1; }

# --size: OpenGL's largest side here (16384x100 renders, 16385x100 was black) and 1e8 pixels at most.
expect_failure "render_frame: --size: '16385x100': a side of 16385 pixels is more than OpenGL renders here (accepted: WIDTHxHEIGHT, e.g. 1200x900, each side 1 to 16384, at most 100000000 pixels in all)" $last out.png --size 16385x100
expect_failure "render_frame: --size: '12000x12000' is 144000000 pixels (accepted:" $last out.png --size 12000x12000
expect_failure "render_frame: --size: '0x10' is not WIDTHxHEIGHT in pixels" $last out.png --size 0x10

# The input: damaged, a directory, a collection, theta of the first frame (NaN everywhere).
echo hi > garbage.vtp
expect_failure "render_frame: garbage.vtp: not a VTK file ParaView can read" garbage.vtp out.png
head -c 3000 $last > cut.vtp
expect_failure "render_frame: cut.vtp: no particles" cut.vtp out.png
mkdir dir.vtp
expect_failure "render_frame: dir.vtp: is a directory, not a .vtp file" dir.vtp out.png
expect_failure "render_frame: frames/sinter.pvd is a collection of frames: give one .vtp of it (the last: frames/sinter_5000.vtp)" frames/sinter.pvd out.png
expect_failure "render_frame: $first: array 'theta_deg' has no finite value (theta is undefined in the first frame" $first out.png --array theta_deg

# A vector is coloured by its magnitude, and the scale is the magnitude's range (it had been x's).
"$scripts/render" $last disp.png --array displacement --size 320x240 > out.txt
range=$(PYTHONPATH=$site python3 -c '
import math, sys
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
r = vtkXMLPolyDataReader(); r.SetFileName(sys.argv[1]); r.Update()
a = r.GetOutput().GetPointData().GetArray("displacement")
m = [math.sqrt(sum(c * c for c in a.GetTuple3(i))) for i in range(a.GetNumberOfTuples())]
print("from %g to %g" % (min(m), max(m)))' $last)
grep -qF "render_frame: disp.png: 320x240, 1000 particles, colours: displacement (magnitude) $range" out.txt ||
  { echo "FAIL: displacement scale: $(cat out.txt), magnitudes $range"; exit 1; }
echo "ok: displacement coloured by its magnitude, $range"
# The coordination number's colours span 0..12 in every frame.
for f in $first $last; do
  "$scripts/render" $f c.png --size 320x240 > out.txt
  grep -qF "colours: coordination from 0 to 12" out.txt || { echo "FAIL: $f: $(cat out.txt)"; exit 1; }
done
echo "ok: coordination colours 0 to 12 in the first and last frames"

# One particle: framed with its radius (it had been an empty white picture).
"$scripts/render" one/sinter_0.vtp one.png --size 320x240 > /dev/null
share=$(coloured one.png)
awk -v s="$share" 'BEGIN { exit !(s > 0.15) }' || { echo "FAIL: one.png: only $share of it coloured"; exit 1; }
echo "ok: one particle fills $share of the picture"

# 16384 pixels wide renders.
"$scripts/render" $last wide.png --size 16384x100 > /dev/null
[[ $(od -An -tu1 -j16 -N4 wide.png | awk '{print $1*16777216 + $2*65536 + $3*256 + $4}') == 16384 ]] ||
  { echo "FAIL: wide.png is not 16384 wide"; exit 1; }
echo "ok: 16384x100"

# A stale DISPLAY is not used (pvbatch had aborted): xvfb-run is.
DISPLAY=:99 "$scripts/render" $last stale.png --size 320x240 > /dev/null 2> err.txt ||
  { echo "FAIL: DISPLAY=:99: $(cat err.txt)"; exit 1; }
[[ -s stale.png ]] || { echo "FAIL: DISPLAY=:99: no picture"; exit 1; }
echo "ok: DISPLAY=:99 ignored"
