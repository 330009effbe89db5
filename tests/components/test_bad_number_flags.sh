#!/usr/bin/env bash
# Every tool refuses a malformed number in a flag with its usage-error status (2; hqp-solve's
# documented 1) and a message naming the flag and the text (std::stod alone aborted hqp-model
# and printed "stod" elsewhere). Each tool stops at its arguments, before any DDS participant
# or file is opened.
# usage: test_bad_number_flags.sh BIN_DIR
set -uo pipefail
BIN=$1
failures=0
check() {  # check RC FLAG TEXT TOOL ARGS...
  local want=$1 flag=$2 text=$3
  shift 3
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [[ $rc -ne $want ]]; then
    echo "FAIL: $* exited $rc (expected $want): $out" >&2
    failures=$((failures + 1))
  elif ! grep -qF -- "$flag" <<< "$out" || ! grep -qF -- "$text" <<< "$out"; then
    echo "FAIL: $* did not name $flag and '$text': $out" >&2
    failures=$((failures + 1))
  else
    echo "ok: $(head -1 <<< "$out")"
  fi
}
check 2 --deadline-ms abc "$BIN/hqp_solver" --deadline-ms abc
check 2 --sync-timeout-ms 5x "$BIN/hqp_solver" --sync-timeout-ms 5x
check 2 --d-s 0.005m "$BIN/hqp-run-summary" --d-s 0.005m
check 2 --steps 1e3 "$BIN/hqp-paper" --steps 1e3
check 2 --margin x "$BIN/hqp-model" --margin x
check 2 --hull-tolerance nan "$BIN/hqp-model" --hull-tolerance nan
check 2 --position a "$BIN/hqp-target" --task hand --position 1,a,3
check 2 --rt-priority 5x "$BIN/robot_state" --rt-priority 5x
# Numbers that parse but are out of range, refused with the flag named (each was taken: a
# negative QoS deadline or lease, a negative --duration that ran until a signal, a negative
# --sync-timeout-ms read as "not given").
check 2 --deadline-ms "must be in (0, 1e9] ms, got -5" "$BIN/hqp_solver" --deadline-ms -5
check 2 --lease-ms "must be in (0, 1e9] ms, got 0" "$BIN/hqp_solver" --lease-ms 0
check 2 --sync-timeout-ms "must be in [0, 1e9] ms, got -5" "$BIN/hqp_solver" --sync-timeout-ms -5
check 2 --deadline-ms "must be in (0, 1e9] ms, got -5" "$BIN/robot_state" --urdf none.urdf --deadline-ms -5
check 2 --duration "must be in [0, 1e9] s, got -1" "$BIN/robot_state" --urdf none.urdf --duration -1
check 2 --command-timeout-ms "must be in (0, 1e9] ms, got 1e300" "$BIN/robot_state" --urdf none.urdf --command-timeout-ms 1e300
check 2 --lease-ms "must be in (0, 1e9] ms, got 0" "$BIN/collision" --urdf none.urdf --level 0 --lease-ms 0
check 2 --duration "must be in [0, 1e9] s, got -1" "$BIN/collision" --urdf none.urdf --level 0 --duration -1
check 2 --duration "must be in [0, 1e9] s, got -1" "$BIN/hqp-record" --output - --duration -1
check 2 --max-samples "must be a whole number in [0, 1e15], got -3" "$BIN/hqp-record" --output - --max-samples -3
check 2 --duration "must be in [0, 1e9] s, got -1" "$BIN/hqp-target" --task hand --position 1,2,3 --duration -1
check 2 --wait-matched "must be a whole number in [0, 1e6], got -1" "$BIN/hqp-target" --task hand --position 1,2,3 --wait-matched -1
check 2 --count "must be a whole number in [0, 1e15], got -3" "$BIN/hqp-test-pub" --count -3
check 2 --rate "must be in (0, 1e6] Hz, got 1e308" "$BIN/hqp-test-pub" --rate 1e308
check 2 --lease-ms "must be in (0, 1e9] ms, got -1" "$BIN/hqp-test-pub" --lease-ms -1
check 2 --wait "must be in [0, 1e9] s, got -2" "$BIN/hqp-loop-bench" --wait -2
check 2 --rate "must be in (0, 1e6] Hz, got 0" "$BIN/hqp-loop-bench" --rate 0
check 2 --probe-priority "must be a whole number in [0, 99], got 100" "$BIN/hqp-loop-bench" --probe-priority 100
check 2 --probe-period-us "must be in [50, 1e6] us, got 10" "$BIN/hqp-loop-bench" --probe-period-us 10
check 2 --every "must be in (0, 1e6] s, got -1" "$BIN/hqp-target" --task hand --position 1,2,3 --alternate-position 1,2,4 --every -1
check 2 --alternate-position "--alternate-position needs 3 values" "$BIN/hqp-target" --task hand --position 1,2,3 --alternate-position 1,2 --every 1
# hqp-topic clamped these without a word (--window 1 meant 2, -n -3 and --samples -3 never stopped).
check 2 --count "must be a whole number in [0, 1e15], got -3" "$BIN/hqp-topic" echo x -n -3
check 2 --timeout "must be in [0, 1e9] s, got -1" "$BIN/hqp-topic" echo x --timeout -1
check 2 --window "must be a whole number in [2, 1e9], got 1" "$BIN/hqp-topic" hz x --window 1
check 2 --samples "must be a whole number in [0, 1e15], got 2.5" "$BIN/hqp-topic" hz x --samples 2.5
check 2 --duration "must be in [0, 1e9] s, got -1" "$BIN/hqp-topic" list --duration -1
check 1 --repeat x "$BIN/hqp-solve" --repeat x
check 2 --repeat 5x "$BIN/hqp-bench" --repeat 5x
check 2 --iterations x "$BIN/hqp-geometry-bench" --iterations x
check 2 --duration "must be in (0, 1e6] s, got -1" "$BIN/hqp-timer-probe" --duration -1
check 2 --period-us "must be in [50, 1e6] us, got 10" "$BIN/hqp-timer-probe" --period-us 10
check 2 --period-us abc "$BIN/hqp-timer-probe" --period-us abc
check 2 --duration "at most 1e7 periods, got 2e+10" "$BIN/hqp-timer-probe" --duration 1e6 --period-us 50
exit $((failures > 0))
