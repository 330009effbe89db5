#!/usr/bin/env bash
# hqp-paper --problems: the closed loop's problems, one HLSP JSON line per step, read back by
# the solver tools: hqp-solve solves every one (warm, along the file, as the loop did) with
# status optimal, and hqp-bench's verification finds every HCOD result equal to the cascade's.
# An unwritable file is refused before the run.
# usage: test_problems_file.sh BIN_DIR SCENARIO
set -euo pipefail
BIN=$1
SCENARIO=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
steps=40
"$BIN/hqp-paper" --scenario "$SCENARIO" --steps $steps --problems "$dir/p.jsonl" --quiet
lines=$(wc -l < "$dir/p.jsonl")
[[ $lines -eq $steps ]] || { echo "FAIL: $lines problem lines, expected $steps" >&2; exit 1; }
"$BIN/hqp-solve" --warm-start --out "$dir/s.jsonl" "$dir/p.jsonl"
optimal=$(grep -c '"status":"optimal"' "$dir/s.jsonl")
[[ $optimal -eq $steps ]] || { echo "FAIL: $optimal of $steps solutions optimal" >&2; exit 1; }
echo "ok: $steps problems written, all solved optimal by hqp-solve --warm-start"
out=$("$BIN/hqp-bench" --no-builtin --file "$dir/p.jsonl" --methods hcod-cold,hcod-warm --repeat 1 --max-seconds 0.01)
grep -q "all agree" <<< "$out" || { echo "FAIL: hqp-bench verification: $out" >&2; exit 1; }
echo "ok: hqp-bench --file: every HCOD result equal to the cascade's"
if "$BIN/hqp-paper" --scenario "$SCENARIO" --steps 2 --problems "$dir/missing/p.jsonl" --quiet 2> "$dir/err"; then
  echo "FAIL: an unwritable problem file was accepted" >&2; exit 1
fi
grep -q "missing/p.jsonl" "$dir/err" || { echo "FAIL: the error does not name the file: $(cat "$dir/err")" >&2; exit 1; }
echo "ok: unwritable file refused: $(cat "$dir/err")"
