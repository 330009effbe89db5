#!/usr/bin/env bash
# README command 1: install what is missing, build, and run the main demo.
# For now the demo is hqp-solve on the humanoid trajectory example with a
# readable summary; it becomes the TALOS graph demo (launch_scripts/talos_demo.sh)
# when that exists.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/launch_scripts/install_deps.sh"
"$root/launch_scripts/build.sh"
if [ -x "$root/launch_scripts/talos_demo.sh" ]; then
  exec "$root/launch_scripts/talos_demo.sh" "$@"
fi
out="$(mktemp -d)/traj_humanoid.solution.jsonl"
"$root/build/bin/hqp-solve" --warm-start --summary --out "$out" \
  "$root/tests/data/hlsp_examples/traj_humanoid.jsonl"
echo "solutions written to $out"
