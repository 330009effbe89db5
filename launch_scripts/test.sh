#!/usr/bin/env bash
# README command 2: install what is missing, build, and run every test.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/launch_scripts/install_deps.sh"
"$root/launch_scripts/build.sh"
# Multi-process DDS tests use their own domain ids and namespaces, so they may
# run side by side; timing-sensitive ones are serialised by ctest RUN_SERIAL.
ctest --test-dir "$root/build" --output-on-failure -j "${HQP_TEST_JOBS:-2}" --timeout 600
