#!/usr/bin/env bash
# Two hosts: the TALOS graph split across two network namespaces joined by a veth pair that
# this test creates and removes (addresses of a private /30 inside the namespaces only; nothing
# in the root namespace changes). Host A (robot): robot_state + collision; host B (controller):
# hqp_solver. UDP only (SHM does not cross namespaces), bound to the veth address by a profile
# file written here. Discovery: multicast (mode "multicast") or a Fast DDS discovery server on
# host A, started by launch_scripts/discovery_server.sh (UDP whitelisted to A's veth address), with
# every participant a CLIENT by its XML profile (mode "server") or by ROS_DISCOVERY_SERVER
# (mode "server_env", the profile's discovery stays SIMPLE).
# Passes when host A records commands answering its states with no hold (so states went A->B,
# collision blocks A->B, commands B->A), and a target sent from B moves the hand.
# usage: test_two_hosts.sh multicast|server|server_env DOMAIN robot_state collision hqp_solver
#                          hqp-record hqp-target hqp-topic hqp-test-pub
# Exit 77 (ctest SKIP) when network namespaces cannot be created here.
set -uo pipefail
mode="$1" domain="$2" robot_state="$3" collision="$4" solver="$5" record="$6" target="$7"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cfg="$root/components/config"
case "$mode" in multicast|server|server_env) ;; *) echo "FAIL: unknown mode $mode"; exit 2 ;; esac

id=$(( $$ % 250 + 1 ))
nsa="hqp_it_a_$$" nsb="hqp_it_b_$$"
va="hqpa$$" vb="hqpb$$"
ipa="10.231.$id.1" ipb="10.231.$id.2"   # a private /30 (10.231.id.0/30)
tmp="$(mktemp -d /tmp/hqp_it_two_hosts_${mode}.XXXXXX)"
pids=()

cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null
  done
  wait 2>/dev/null
  # Anything still running inside the test's namespaces was started by this test (e.g. a server
  # whose wrapper was SIGKILLed): a namespace lives on while a process holds it.
  for ns in "$nsa" "$nsb"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null; done
  done
  ip netns del "$nsa" 2>/dev/null
  ip netns del "$nsb" 2>/dev/null
  fastdds shm clean >/dev/null 2>&1 || true
}
trap cleanup EXIT

if ! ip netns add "$nsa" 2>"$tmp/netns.err"; then
  echo "SKIP: cannot create a network namespace here ($(cat "$tmp/netns.err")); run as root with CAP_SYS_ADMIN"
  exit 77
fi
ip netns add "$nsb" || { echo "SKIP: second namespace: failed"; exit 77; }
# The veth pair is created inside A with its peer put straight into B: it never exists in the
# root namespace.
ip -n "$nsa" link add "$va" type veth peer name "$vb" netns "$nsb" || { echo "FAIL: veth"; exit 1; }
ip -n "$nsa" addr add "$ipa/30" dev "$va"
ip -n "$nsb" addr add "$ipb/30" dev "$vb"
for ns in "$nsa" "$nsb"; do ip -n "$ns" link set lo up; done
if [ "$mode" = multicast ]; then
  ip -n "$nsa" link set "$va" up multicast on
  ip -n "$nsb" link set "$vb" up multicast on
  ip -n "$nsa" route add 224.0.0.0/4 dev "$va"
  ip -n "$nsb" route add 224.0.0.0/4 dev "$vb"
else
  # A network without multicast: no multicast flag, no multicast route, so discovery can only
  # go through the server.
  ip -n "$nsa" link set "$va" up multicast off
  ip -n "$nsb" link set "$vb" up multicast off
fi
# Wait (with a timeout) for the link to be up on both ends and for lo to be up: a fresh
# namespace's lo is down, and traffic between two processes of one host to the host's own veth
# address goes through lo.
link_up() { ip -n "$1" link show "$2" | grep -q "LOWER_UP"; }
for _ in $(seq 50); do link_up "$nsa" "$va" && link_up "$nsb" "$vb" && link_up "$nsa" lo && link_up "$nsb" lo && break; sleep 0.1; done
for l in "$nsa:$va" "$nsb:$vb" "$nsa:lo" "$nsb:lo"; do
  link_up "${l%%:*}" "${l#*:}" || { echo "FAIL: ${l#*:} not up in ${l%%:*}"; ip -n "${l%%:*}" link show; exit 1; }
done

# One profile per host: UDPv4 bound to the host's veth address (hqp_dds_common refuses a UDP
# transport without whitelist). Same discovery timing as components/config/dds_profiles.xml.
profile() {  # profile NAME ADDRESS
  cat <<EOF
    <transport_descriptor><transport_id>udp_$1</transport_id><type>UDPv4</type>
      <interfaceWhiteList><address>$2</address></interfaceWhiteList></transport_descriptor>
EOF
}
participant() {
  local client=""
  if [ "$mode" = server ]; then
    # A CLIENT of the discovery server on host A (server id 0: GUID prefix 44.53.00.5f...).
    # (mode server_env: SIMPLE here, Fast DDS makes it a CLIENT of ROS_DISCOVERY_SERVER.)
    client="<discoveryProtocol>CLIENT</discoveryProtocol><discoveryServersList>
          <RemoteServer prefix=\"44.53.00.5f.45.50.52.4f.53.49.4d.41\"><metatrafficUnicastLocatorList><locator>
            <udpv4><address>$ipa</address><port>11811</port></udpv4></locator></metatrafficUnicastLocatorList></RemoteServer>
        </discoveryServersList>"
  fi
  cat <<EOF
    <participant profile_name="$1"><rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports><transport_id>udp_$1</transport_id></userTransports>
      <builtin><discovery_config>$client
        <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
        <leaseDuration><sec>3</sec></leaseDuration>
      </discovery_config></builtin>
    </rtps></participant>
EOF
}
cat >"$tmp/veth_profiles.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <transport_descriptors>
$(profile hqp_veth_a "$ipa")
$(profile hqp_veth_b "$ipb")
  </transport_descriptors>
$(participant hqp_veth_a)
$(participant hqp_veth_b)
</profiles></dds>
EOF

export HQP_DDS_PROFILES_FILE="$tmp/veth_profiles.xml" HQP_DOMAIN_ID="$domain" HQP_NAMESPACE="two_hosts_$$"
if [ "$mode" != multicast ]; then
  # The server's UDP must be whitelisted to $ipa like its clients' (launch_scripts/discovery_server.sh):
  # a server with the builtin transports (`fast-discovery-server -i 0 -l $ipa`) sends its replies to
  # the clients of its own host to 127.0.0.1, where clients bound to $ipa never receive them.
  ip netns exec "$nsa" bash "$root/launch_scripts/discovery_server.sh" --address "$ipa" --port 11811 --id 0 \
    >"$tmp/discovery_server.log" 2>&1 &
  pids+=($!)
  [ "$mode" = server_env ] && export ROS_DISCOVERY_SERVER="$ipa:11811"
fi
on_a() { local name="$1"; shift; HQP_DDS_PROFILE=hqp_veth_a ip netns exec "$nsa" "$@" >"$tmp/$name.log" 2>&1 & pids+=($!); }
on_b() { local name="$1"; shift; HQP_DDS_PROFILE=hqp_veth_b ip netns exec "$nsb" "$@" >"$tmp/$name.log" 2>&1 & pids+=($!); }

on_b hqp_solver "$solver" --stack "$cfg/talos_stack.json"
on_a collision "$collision" --config "$cfg/collision_talos.json"
on_a robot_state "$robot_state" --config "$cfg/robot_state_talos.json"
# Wait (timeout 30 s) until the graph is matched end to end: robot_state on A tracks commands of
# the solver on B, which sends none but holds until it has states from A and collision blocks
# from A. Discovery takes 1-2 s here, longer with 2.9.1's missed first reply.
source "$(dirname "${BASH_SOURCE[0]}")/../support/wait_log.sh"  # wait_log FILE PATTERN TIMEOUT_S
t0=$(date +%s.%N) matched=1
# robot_state logs "tracking commands" at the first tracking command, or "commands resumed" when
# the solver's first commands were holds followed by a gap past the 20 ms timeout (a slow first
# collision block): both mean tracking commands arrive.
if wait_log "$tmp/robot_state.log" "tracking commands\|commands resumed" 30; then
  echo "graph matched across the hosts ($mode discovery) in $(python3 -c "import time; print(f'{time.time() - $t0:.1f}')") s"
else
  echo "FAIL: robot_state on A received no tracking command within 30 s (logs in $tmp)"
  matched=0
fi
# Host A records 1000 commands and diagnostics (waits for discovery across the veth: <= 30 s).
HQP_DDS_PROFILE=hqp_veth_a ip netns exec "$nsa" "$record" --output "$tmp/a.jsonl" \
  --topics joint_velocity_command,solver_diagnostics --max-samples 2000 --duration 30 2>"$tmp/record.log"
rc=$?
# A target from host B, acknowledged by the solver there; host A must see the hand move.
HQP_DDS_PROFILE=hqp_veth_b ip netns exec "$nsb" "$target" --task right_hand --position 0.40,-0.25,0.90 \
  --wait-matched 1 --timeout 15 2>"$tmp/target.log"
rc_t=$?

fail=0
[ $matched -eq 1 ] || fail=1
[ $rc -eq 0 ] || { echo "FAIL: host A did not receive 2000 samples from host B's solver (logs in $tmp)"; fail=1; }
[ $rc_t -eq 0 ] || { echo "FAIL: target not acknowledged (logs in $tmp)"; fail=1; }
if [ $fail -eq 0 ]; then
  python3 - "$tmp/a.jsonl" <<'EOF' || fail=1
import json, sys
cmds, diags = [], []
for line in open(sys.argv[1]):
    r = json.loads(line)
    (cmds if r["topic"] == "joint_velocity_command" else diags).append(r["data"])
track = [c for c in cmds if c["mode"] == 0]
hold_diags = [d for d in diags if "hold" in d["status_text"]]
last = diags[-1] if diags else {}
print(f"host A received {len(cmds)} commands ({len(track)} tracking) and {len(diags)} diagnostics; "
      f"levels {list(zip(last.get('level_names', []), last.get('level_rows', [])))}")
ok = len(track) > 100 and last and "hold" not in last["status_text"]
# The collision block from host A reached the solver on host B (the required level is not held).
if not ok:
    print("FAIL: no tracking commands, or the solver holds (collision block not received):",
          last.get("status_text"))
sys.exit(0 if ok else 1)
EOF
fi
grep -q "robot state received" "$tmp/hqp_solver.log" || { echo "FAIL: solver on B got no state"; fail=1; }
[ $fail -eq 0 ] && echo "PASS: two hosts ($mode discovery), $ipa <-> $ipb" || { echo "logs in $tmp"; tail -n 3 "$tmp"/*.log; }
exit $fail
