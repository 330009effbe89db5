#!/usr/bin/env bash
# README command 2: install what is missing, build, and run every test.
# usage: launch_scripts/test.sh   (no arguments; HQP_TEST_JOBS: parallel tests, default 2;
#        HQP_BUILD_JOBS: build jobs, default nproc). Exit status: ctest's.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case ${1:-} in
  "") ;;
  -h|--help) sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "test.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
esac
"$root/launch_scripts/install_deps.sh"
"$root/launch_scripts/build.sh"
# Multi-process DDS tests use their own domain ids and namespaces, so they may
# run side by side; timing-sensitive ones are serialised by ctest RUN_SERIAL.
ctest --test-dir "$root/build" --output-on-failure -j "${HQP_TEST_JOBS:-2}" --timeout 600
