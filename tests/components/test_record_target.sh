#!/usr/bin/env bash
# hqp-record and hqp-target against a running robot_state (loopback profile; no sleep: every
# step waits for discovery or samples with a timeout).
# usage: test_record_target.sh ROBOT_STATE HQP_RECORD HQP_TARGET ROBOT_STATE_CONFIG
set -euo pipefail
ROBOT_STATE=$1
RECORD=$2
TARGET=$3
CONFIG=$4
DOMAIN=89
NS=record_target_test_$$
DDS=(--domain "$DOMAIN" --namespace "$NS")
WORK=$(mktemp -d)
fail() { echo "FAIL: $*" >&2; for f in "$WORK"/*.log; do echo "--- $f"; cat "$f"; done >&2; exit 1; }

"$ROBOT_STATE" "${DDS[@]}" --config "$CONFIG" 2> "$WORK/robot_state.log" &
RS_PID=$!
cleanup() {
  kill "$RS_PID" 2> /dev/null || true
  wait "$RS_PID" 2> /dev/null || true
  fastdds shm clean > /dev/null 2>&1 || true
  rm -rf "$WORK"
}
trap cleanup EXIT

"$RECORD" --help | grep -q -- "--max-samples" || fail "hqp-record --help"
"$TARGET" --help | grep -q -- "--orientation" || fail "hqp-target --help"
if "$TARGET" "${DDS[@]}" --task hand 2> /dev/null; then fail "hqp-target without a target value"; fi
if "$RECORD" "${DDS[@]}" 2> /dev/null; then fail "hqp-record without --output"; fi

# robot_state samples: 200 of them, JSON with topic, time and data, seq increasing by one
# (best effort on loopback may drop one: increasing is required, gaps are counted).
"$RECORD" "${DDS[@]}" --topics robot_state --output "$WORK/state.jsonl" --max-samples 200 --duration 20 \
  2> "$WORK/record.log" || fail "hqp-record robot_state"
python3 - "$WORK/state.jsonl" <<'PY' || fail "robot_state JSONL"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
assert len(lines) >= 200, len(lines)
assert all(l["topic"] == "robot_state" and l["t"] > 0 for l in lines)
seqs = [l["data"]["seq"] for l in lines]
assert all(b > a for a, b in zip(seqs, seqs[1:])), "seq not increasing"
print("robot_state: %d samples, seq %d..%d, %d gap(s)" % (len(seqs), seqs[0], seqs[-1], seqs[-1] - seqs[0] + 1 - len(seqs)))
PY
# The exit line counts what the file holds, in all and per topic, although robot_state went on
# publishing while the recorder stopped.
n=$(wc -l < "$WORK/state.jsonl")
grep -qF "recorded $n sample(s) (robot_state $n)" "$WORK/record.log" ||
  fail "recorder exit line: $n lines in the file, $(grep -F 'recorded' "$WORK/record.log")"

# hqp-target: a recorder on task_targets gets the latched target; hqp-target exits 0 once the
# recorder acknowledged it.
"$RECORD" "${DDS[@]}" --topics task_targets --output "$WORK/target.jsonl" --max-samples 1 --duration 20 \
  2> "$WORK/record_target.log" &
REC_PID=$!
"$TARGET" "${DDS[@]}" --task hand_left --position 0.4,0.2,0.9 --orientation 0,0,0,1 --frame world \
  --wait-matched 1 --timeout 20 2> "$WORK/target.log" || fail "hqp-target --wait-matched"
wait "$REC_PID" || fail "recorder of task_targets"
python3 - "$WORK/target.jsonl" <<'PY' || fail "task_targets JSONL"
import json, sys
d = json.loads(open(sys.argv[1]).readline())
assert d["topic"] == "task_targets", d
t = d["data"]
assert t["task"] == "hand_left" and t["kind"] == 2, t
assert abs(t["pose"]["position"]["x"] - 0.4) < 1e-12 and t["pose"]["orientation"]["w"] == 1, t
print("task_targets:", json.dumps(t))
PY

# --alternate-position with --every: one writer switches the position between the two points
# (bench_loop.sh's reach scenario); the recorder sees them in turn, and hqp-target stops itself
# after --duration, counting what it published.
"$RECORD" "${DDS[@]}" --topics task_targets --output "$WORK/alternate.jsonl" --max-samples 3 --duration 20 \
  2> "$WORK/record_alternate.log" &
REC_PID=$!
"$TARGET" "${DDS[@]}" --task right_hand --position 0.4,-0.25,0.9 --alternate-position 0.3,-0.35,0.95 --every 0.3 \
  --duration 1.65 2> "$WORK/target_alternate.log" || fail "hqp-target --every"
grep -qF "published 6 targets, switching every 0.3 s" "$WORK/target_alternate.log" ||
  fail "hqp-target --every: $(grep -F published "$WORK/target_alternate.log")"
wait "$REC_PID" || fail "recorder of the alternating targets"
python3 - "$WORK/alternate.jsonl" <<'PY' || fail "alternating task_targets JSONL"
import json, sys
xs = [json.loads(l)["data"]["pose"]["position"]["x"] for l in open(sys.argv[1])]
assert len(xs) == 3, xs
assert all(x in (0.4, 0.3) for x in xs), xs
assert all(a != b for a, b in zip(xs, xs[1:])), "not alternating: %s" % xs
print("alternating targets:", xs)
PY

# A late recorder still gets the target of a writer that stays alive (transient local).
"$TARGET" "${DDS[@]}" --task posture --values 0.1,0.2,0.3 2> "$WORK/target2.log" &
TGT_PID=$!
"$RECORD" "${DDS[@]}" --topics task_targets --output "$WORK/late.jsonl" --max-samples 1 --duration 20 \
  2> "$WORK/record_late.log" || fail "late recorder"
kill -INT "$TGT_PID"; wait "$TGT_PID" || fail "hqp-target did not stop cleanly on SIGINT"
grep -q '"values":\[0.1,0.2,0.3\]' "$WORK/late.jsonl" || fail "late target: $(cat "$WORK/late.jsonl")"

# A recorder says when the writer of a topic comes and goes, and counts each topic at exit
# (robot_state stops cleanly: its writer is unmatched at once, no lease to wait for).
source "$(dirname "${BASH_SOURCE[0]}")/../support/wait_log.sh"
wait_line() { wait_log "$1" "$2" 20 -F; }  # wait_line FILE TEXT: until TEXT is in FILE, 20 s at most
"$RECORD" "${DDS[@]}" --topics robot_state,solver_diagnostics --output "$WORK/gone.jsonl" --duration 30 \
  2> "$WORK/record_gone.log" &
GONE_PID=$!
wait_line "$WORK/record_gone.log" "robot_state: writer matched (1 matched)" || fail "recorder: no 'writer matched' line"
wait_line "$WORK/gone.jsonl" '"topic":"robot_state"' || fail "recorder: no robot_state sample"
kill -INT "$RS_PID"; wait "$RS_PID" || fail "robot_state did not stop cleanly on SIGINT"
grep -q "missed cycle(s)" "$WORK/robot_state.log" || fail "robot_state exit report"
wait_line "$WORK/record_gone.log" "robot_state: writer gone (0 matched)" || fail "recorder: no 'writer gone' line"
kill -INT "$GONE_PID"; wait "$GONE_PID" || fail "recorder did not stop cleanly on SIGINT"
n=$(grep -c '"topic":"robot_state"' "$WORK/gone.jsonl")
grep -qF "(robot_state $n, solver_diagnostics 0)" "$WORK/record_gone.log" || fail "recorder exit line: per-topic counts ($n states)"
echo "hqp-record / hqp-target: all checks passed"
