#!/usr/bin/env bash
# Inspection with an independent DDS implementation: a Cyclone DDS reader (Debian cyclonedds,
# idlc on a ROS 2-spelled copy of idl/'s JointState) receives the JointState samples that a Fast
# DDS writer (hqp-test-pub, profile hqp_udp_loopback: Cyclone cannot use Fast DDS's SHM) publishes
# on rt/<ns>/joint_states. Cyclone is confined to 127.0.0.1 without multicast (unicast peer
# 127.0.0.1): no traffic leaves the loopback.
# usage: test_inspect_cyclone.sh DOMAIN hqp_cyclone_reader robot_state collision hqp_solver
#                                hqp-record hqp-target hqp-topic hqp-test-pub
set -uo pipefail
domain="$1" reader="$2" test_pub="${9}"
ns="cyclone_$$"
tmp="$(mktemp -d /tmp/hqp_it_cyclone.XXXXXX)"
export CYCLONEDDS_URI="<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>"
HQP_DDS_PROFILE=hqp_udp_loopback "$test_pub" --domain "$domain" --namespace "$ns" --type JointState \
  --rate 100 >"$tmp/test_pub.log" 2>&1 &
pub=$!
trap 'kill -TERM $pub 2>/dev/null; wait $pub 2>/dev/null; fastdds shm clean >/dev/null 2>&1' EXIT
"$reader" "$domain" "rt/$ns/joint_states" 20 20 | tee "$tmp/cyclone.log"
rc=${PIPESTATUS[0]}
[ $rc -eq 0 ] && echo "PASS: Cyclone DDS read rt/$ns/joint_states from Fast DDS" || echo "FAIL (logs in $tmp)"
exit $rc
