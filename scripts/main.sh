#!/usr/bin/env bash
# The main command: installs the Debian packages (as root), builds, and runs the main job.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
"$root/scripts/run_main_job.sh"
