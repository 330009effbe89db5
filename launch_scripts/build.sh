#!/usr/bin/env bash
# Configures and builds the whole project into build/ (Release, -O3).
# Usage: launch_scripts/build.sh [extra cmake -D options]   (HQP_BUILD_JOBS: jobs, default nproc)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ ${1:-} == -h || ${1:-} == --help ]]; then sed -n '2,3p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
jobs="${HQP_BUILD_JOBS:-$(nproc)}"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$root/build" -j "$jobs"
