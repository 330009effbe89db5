#!/usr/bin/env bash
# Inspection with tshark's RTPS dissector: a RobotState writer (hqp-test-pub) and a reader
# (hqp-record) on the SHM-off profile hqp_udp_loopback; tshark captures on lo only, with a
# capture filter on this domain's RTPS ports (7400 + 250 * domain + 0..249), and must show the
# topic name rt/<ns>/robot_state, the ROS 2-style type name and DATA submessages carrying samples.
# usage: test_inspect_tshark.sh DOMAIN robot_state collision hqp_solver hqp-record hqp-target
#                               hqp-topic hqp-test-pub
# Exit 77 (SKIP) when tshark is not installed or cannot capture (no CAP_NET_RAW).
set -uo pipefail
domain="$1" record="$5" test_pub="$8"
ns="tshark_$$"
tmp="$(mktemp -d /tmp/hqp_it_tshark.XXXXXX)"
command -v tshark >/dev/null || { echo "SKIP: tshark not installed (launch_scripts/install_deps.sh)"; exit 77; }
# RTPS is found by a heuristic dissector, and tshark tries dissectors registered on a port
# first: when Fast DDS's sending socket got an ephemeral port that one claims (47000, "HCrt",
# in a CI run of 2026-12-22: 17 of 106 DATA submessages decoded), its packets were not read as
# RTPS. The heuristic goes first; that run's capture is kept and checked here.
rtps_of() { local f="$1"; shift; tshark -o udp.try_heuristic_first:TRUE -r "$f" "$@" 2>/dev/null; }
stored="$(dirname "$0")/../data/pcap/rtps_sender_port_47000.pcap"
stored_data=$(rtps_of "$stored" -Y "rtps.sm.id == 0x15" | wc -l)
[ "$stored_data" -eq 106 ] || { echo "FAIL: the stored capture decodes $stored_data DATA submessages, not 106"; exit 1; }
base=$((7400 + 250 * domain))
pids=()
trap 'for p in "${pids[@]}"; do kill -TERM $p 2>/dev/null; done; wait 2>/dev/null; fastdds shm clean >/dev/null 2>&1' EXIT

tshark -i lo -f "udp portrange $base-$((base + 249))" -w "$tmp/rtps.pcap" >"$tmp/tshark.log" 2>&1 &
pids+=($!)
# Wait (bounded) until tshark says it captures.
for _ in $(seq 100); do grep -q "Capturing on" "$tmp/tshark.log" && break; sleep 0.1; done
grep -q "Capturing on" "$tmp/tshark.log" || { echo "SKIP: tshark cannot capture on lo: $(cat "$tmp/tshark.log")"; exit 77; }

export HQP_DDS_PROFILE=hqp_udp_loopback
"$test_pub" --domain "$domain" --namespace "$ns" --type RobotState --rate 100 >"$tmp/test_pub.log" 2>&1 &
pids+=($!)
"$record" --domain "$domain" --namespace "$ns" --topics robot_state --output "$tmp/rec.jsonl" \
  --max-samples 50 --duration 20 2>"$tmp/record.log" || { echo "FAIL: no samples over UDP (logs in $tmp)"; exit 1; }
kill -TERM "${pids[1]}"; wait "${pids[1]}" 2>/dev/null
kill -TERM "${pids[0]}"; wait "${pids[0]}" 2>/dev/null
pids=()

rtps() { rtps_of "$tmp/rtps.pcap" "$@"; }
topics=$(rtps -Y rtps.param.topicName -T fields -e rtps.param.topicName -e rtps.param.typeName | sort -u)
echo "topics seen by tshark:"; echo "$topics" | sed 's/^/  /'
data=$(rtps -Y "rtps.sm.id == 0x15" | wc -l)   # DATA submessages
echo "RTPS DATA frames: $data"
fail=0
echo "$topics" | grep -q "rt/$ns/robot_state.*hqp_msgs::msg::dds_::RobotState_" || { echo "FAIL: topic/type not seen"; fail=1; }
[ "$data" -ge 50 ] || { echo "FAIL: fewer than 50 DATA frames"; fail=1; }
[ $fail -eq 0 ] && echo "PASS: tshark sees rt/$ns/robot_state and its samples" || echo "capture in $tmp/rtps.pcap"
exit $fail
