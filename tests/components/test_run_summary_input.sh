#!/usr/bin/env bash
# hqp-run-summary on recordings it cannot use: exit 1 with the file (and line) named, never an
# unnamed JSON library message or a summary of nothing.
# usage: test_run_summary_input.sh BIN_DIR URDF
set -uo pipefail
BIN=$1
URDF=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
expect() {  # expect TEXT FILE: exit 1 and TEXT in the output
  local out rc
  out=$("$BIN/hqp-run-summary" --recording "$2" --urdf "$URDF" --free-flyer 2>&1)
  rc=$?
  if [[ $rc -ne 1 ]] || ! grep -qF -- "$1" <<< "$out"; then
    echo "FAIL: $2: exit $rc, expected 1 and '$1': $out" >&2
    failures=$((failures + 1))
  else
    echo "ok: $out"
  fi
}
: > "$work/empty.jsonl"
expect "empty.jsonl: no robot_state sample" "$work/empty.jsonl"
# A line cut by a kill is skipped; a record that parses but lacks a field names its line.
printf '{"topic":"robot_state","t":1,"da\n{"topic":"robot_state","t":1,"data":{"name":[]}}\n' > "$work/fields.jsonl"
expect "fields.jsonl: line 2: " "$work/fields.jsonl"
printf '{"topic":"solver_diagnostics","t":1,"data":{"solve_time":"fast"}}\n' > "$work/diag.jsonl"
expect "diag.jsonl: line 1: [json.exception.type_error" "$work/diag.jsonl"
printf '{"topic":"task_targets","t":1,"data":{"task":"right_hand","pose":{}}}\n' > "$work/target.jsonl"
expect "target.jsonl: line 1: [json.exception.out_of_range" "$work/target.jsonl"
expect "cannot" "$work/missing.jsonl"
exit $((failures > 0))
