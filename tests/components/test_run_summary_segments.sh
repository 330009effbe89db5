#!/usr/bin/env bash
# hqp-run-summary gives each robot state to the hand target published last before the state's
# own stamp, not to the last target in file order: a recorder may receive a target seconds after
# the solver did (reliable repair at the writer's next heartbeat), and the states meanwhile were
# counted as the old target's end. Two TALOS states from a demo recording (tests/data/run_summary:
# A with the hand at target 1, B at target 2, both reached), and target 2's sample written after
# B although stamped before it.
# usage: test_run_summary_segments.sh BIN_DIR TALOS_DIR DATA_FILE
set -euo pipefail
BIN=$1 TALOS=$2 DATA=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 - "$DATA" "$work/late_target.jsonl" <<'PY'
import json, sys
a, b = [json.loads(l) for l in open(sys.argv[1])]
def stamp(d):
    return d["header"]["stamp"]["sec"] + 1e-9 * d["header"]["stamp"]["nanosec"]
def target(x, y, z, t, received):
    s, ns = int(t), int(round((t - int(t)) * 1e9))
    return {"topic": "task_targets", "t": received, "data": {"task": "right_hand",
            "header": {"stamp": {"sec": s, "nanosec": ns}, "frame_id": ""}, "kind": 0,
            "pose": {"position": {"x": x, "y": y, "z": z}, "orientation": {"x": 0, "y": 0, "z": 0, "w": 1}},
            "values": []}}
ta, tb = stamp(a["data"]), stamp(b["data"])
mid = ta + 0.5 * (tb - ta)
lines = [target(0.40, -0.25, 0.90, ta - 1.0, ta - 0.9), a, b,
         target(0.35, -0.45, 1.05, mid, tb + 3.0)]  # received 3 s after B, published before it
with open(sys.argv[2], "w") as f:
    for r in lines:
        f.write(json.dumps(r) + "\n")
PY
out=$("$BIN/hqp-run-summary" --recording "$work/late_target.jsonl" --urdf "$TALOS/talos_reduced.urdf" \
        --srdf "$TALOS/talos.srdf" --free-flyer 2>&1) || { echo "FAIL: exit $?: $out" >&2; exit 1; }
echo "$out"
check() {  # check K: target K's line has 1 state and an error below 1e-6 m
  local line err
  line=$(grep -E "^  target $1 \[" <<< "$out") || { echo "FAIL: no line for target $1" >&2; exit 1; }
  [[ $line == *"(1 states)" ]] || { echo "FAIL: target $1 should hold one state: $line" >&2; exit 1; }
  err=$(sed -E 's/.*hand error at its end ([^ ]+) m.*/\1/' <<< "$line")
  python3 -c "import sys; sys.exit(0 if float('$err') < 1e-6 else 1)" ||
    { echo "FAIL: target $1's hand error $err m (the states were given to the wrong target)" >&2; exit 1; }
}
check 1
check 2
echo "hqp-run-summary segments: all checks passed"
