#!/usr/bin/env bash
# The main command: installs the Debian packages (as root), builds, and runs the main job:
# System 1 of the paper packed and sintered end to end (scripts/run_case.sh: sinter-post CSV and VTK,
# plots, ParaView pictures in results/case/), then two spheres against the exact solution
# (scripts/run_main_job.sh, results/two_spheres/).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
"$root/scripts/run_case.sh" "$@"
"$root/scripts/run_main_job.sh"
