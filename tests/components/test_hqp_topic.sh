#!/usr/bin/env bash
# hqp-topic list / echo / hz against a running hqp-test-pub process (loopback profile; no sleep:
# every step waits for discovery or samples with a timeout).
# usage: test_hqp_topic.sh HQP_TOPIC HQP_TEST_PUB
set -euo pipefail
TOPIC_TOOL=$1
PUB=$2
DOMAIN=83
NS=hqp_topic_test_$$
DDS=(--domain "$DOMAIN" --namespace "$NS")
WORK=$(mktemp -d)
fail() { echo "FAIL: $*" >&2; exit 1; }

"$PUB" "${DDS[@]}" --type all --rate 100 2> "$WORK/pub.log" &
PUB_PID=$!
cleanup() {
  kill "$PUB_PID" 2> /dev/null || true
  wait "$PUB_PID" 2> /dev/null || true
  fastdds shm clean > /dev/null 2>&1 || true
  rm -rf "$WORK"
}
trap cleanup EXIT

"$TOPIC_TOOL" --help | grep -q "hz TOPIC" || fail "--help"

TOPICS=robot_state,joint_states,constraint_blocks,joint_velocity_command,solver_diagnostics,task_targets
"$TOPIC_TOOL" "${DDS[@]}" list --wait-for "$TOPICS" --timeout 10 > "$WORK/list.txt" || fail "list --wait-for"
cat "$WORK/list.txt"
for pair in robot_state:hqp_msgs::msg::dds_::RobotState_ joint_states:sensor_msgs::msg::dds_::JointState_ \
            constraint_blocks:hqp_msgs::msg::dds_::ConstraintBlock_ \
            joint_velocity_command:hqp_msgs::msg::dds_::JointVelocityCommand_ \
            solver_diagnostics:hqp_msgs::msg::dds_::SolverDiagnostics_ task_targets:hqp_msgs::msg::dds_::TaskTarget_; do
  topic=${pair%%:*}; type=${pair#*:}
  grep -Eq "^rt/$NS/$topic +$type +writers=1" "$WORK/list.txt" || fail "list: $topic $type"
done

# echo: every type, as valid JSON with the fields of its message (three names of the ROS 2 form too).
declare -A FIELD=([robot_state]=base_pose [joint_states]=effort [constraint_blocks]=row_names
                  [joint_velocity_command]=state_seq [solver_diagnostics]=level_slack_norms
                  [task_targets]=pose)
for topic in "${!FIELD[@]}"; do
  "$TOPIC_TOOL" "${DDS[@]}" echo "$topic" -n 2 --timeout 10 > "$WORK/$topic.jsonl" || fail "echo $topic"
  [ "$(wc -l < "$WORK/$topic.jsonl")" -eq 2 ] || fail "echo $topic: not 2 lines"
  python3 -c "import json,sys; [json.loads(l)['${FIELD[$topic]}'] for l in open(sys.argv[1])]" \
    "$WORK/$topic.jsonl" || fail "echo $topic: bad JSON"
done
"$TOPIC_TOOL" --domain "$DOMAIN" echo "/$NS/robot_state" -n 1 --timeout 10 | grep -q '"seq"' || fail "echo /ns/topic"
"$TOPIC_TOOL" --domain "$DOMAIN" echo "rt/$NS/robot_state" -n 1 --timeout 10 | grep -q '"seq"' || fail "echo rt/ns/topic"

# hz: 100 Hz within 30 %.
"$TOPIC_TOOL" "${DDS[@]}" hz robot_state --samples 200 --window 100 --timeout 10 > "$WORK/hz.txt" || fail "hz"
cat "$WORK/hz.txt"
rate=$(awk '/^total rate/ {print $3}' "$WORK/hz.txt")
python3 -c "import sys; r=float(sys.argv[1]); sys.exit(0 if 70 < r < 130 else 1)" "$rate" || fail "hz rate $rate"

# A topic nobody writes: exit 1 after the timeout.
if "$TOPIC_TOOL" "${DDS[@]}" echo no_such_topic -n 1 --timeout 1 2> /dev/null; then fail "echo of a missing topic"; fi
echo "hqp-topic: all checks passed"
