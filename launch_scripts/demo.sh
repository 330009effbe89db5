#!/usr/bin/env bash
# README command 1: install what is missing, build, and run the main demo.
# The demo is the TALOS graph (launch_scripts/talos_demo.sh, docs/deployment.md);
# without it (not executable), hqp-solve on the humanoid trajectory example.
# usage: launch_scripts/demo.sh [talos_demo.sh options]   (--help: this, then talos_demo's)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ ${1:-} == -h || ${1:-} == --help ]]; then
  sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//'
  [ -x "$root/launch_scripts/talos_demo.sh" ] && { echo; "$root/launch_scripts/talos_demo.sh" --help; }
  exit 0
fi
"$root/launch_scripts/install_deps.sh"
"$root/launch_scripts/build.sh"
if [ -x "$root/launch_scripts/talos_demo.sh" ]; then
  exec "$root/launch_scripts/talos_demo.sh" "$@"
fi
out="$(mktemp -d)/traj_humanoid.solution.jsonl"
"$root/build/bin/hqp-solve" --warm-start --summary --out "$out" \
  "$root/tests/data/hlsp_examples/traj_humanoid.jsonl"
echo "solutions written to $out"
