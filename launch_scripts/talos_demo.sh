#!/usr/bin/env bash
# The TALOS demo graph on one host: robot_state (1 kHz simulation) + collision (self-collision
# and table dampers) + hqp_solver (components/config/talos_stack.json) + hqp-record, then a reach
# scenario: the right hand goes to the stack's initial target, then to two targets sent with
# hqp-target. At the end (or on Ctrl-C) every process is stopped (SIGTERM, then SIGKILL after 5 s),
# `fastdds shm clean` runs, and hqp-run-summary prints the hand error, the joint-limit and
# collision margins, the feet/CoM drift and the solver statistics of the recording.
#
# usage: launch_scripts/talos_demo.sh [--phase S] [--domain N] [--namespace NS] [--profile P]
#                                     [--run-dir DIR] [--keep-recording]
#   --phase S     seconds per scenario phase (default 4; 3 phases: about 15 s in all)
#   --domain N    DDS domain (default $HQP_DOMAIN_ID or 0)
#   --namespace   topic namespace (default talos_demo_<pid>: several demos may share a domain)
#   --profile P   participant profile of components/config/dds_profiles.xml (default hqp_local)
#   --run-dir D   logs and recording here (default: a new /tmp/hqp_talos_demo.XXXXXX)
# Binaries: $HQP_BIN_DIR (default build/bin). Exit status: 0, or 1 if a process failed.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${HQP_BIN_DIR:-$root/build/bin}"
cfg="$root/components/config"
robots="$root/geometry/robots/talos"

phase=4
domain="${HQP_DOMAIN_ID:-0}"
ns="talos_demo_$$"
profile="${HQP_DDS_PROFILE:-hqp_local}"
run_dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --phase) phase="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --namespace) ns="$2"; shift 2 ;;
    --profile) profile="$2"; shift 2 ;;
    --run-dir) run_dir="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "talos_demo: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
for exe in robot_state collision hqp_solver hqp-record hqp-target hqp-run-summary; do
  [ -x "$bin/$exe" ] || { echo "talos_demo: $bin/$exe missing (run launch_scripts/build.sh)" >&2; exit 1; }
done
[ -n "$run_dir" ] || run_dir="$(mktemp -d /tmp/hqp_talos_demo.XXXXXX)"
mkdir -p "$run_dir"

# Network rule: every participant uses the project's loopback profile file.
export HQP_DDS_PROFILES_FILE="$cfg/dds_profiles.xml"
export HQP_DDS_PROFILE="$profile"
export HQP_DOMAIN_ID="$domain"
export HQP_NAMESPACE="$ns"

echo "talos_demo: domain $domain, namespace $ns, profile $profile"
echo "talos_demo: logs and recording in $run_dir"

declare -A pids=()     # name -> pid of the long-running processes
failed=0
stopping=0

stop_all() {
  stopping=1
  local name pid
  for name in hqp-record hqp_solver collision robot_state; do
    pid="${pids[$name]:-}"
    [ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null
  done
  for name in hqp-record hqp_solver collision robot_state; do
    pid="${pids[$name]:-}"
    [ -n "$pid" ] || continue
    local waited=0
    while kill -0 "$pid" 2>/dev/null && [ $waited -lt 50 ]; do sleep 0.1; waited=$((waited + 1)); done
    if kill -0 "$pid" 2>/dev/null; then
      echo "talos_demo: $name (pid $pid) did not stop on SIGTERM: SIGKILL" >&2
      kill -KILL "$pid" 2>/dev/null
      failed=1
    fi
    wait "$pid" 2>/dev/null
    local rc=$?
    if [ $rc -ne 0 ] && [ $rc -ne 130 ]; then
      echo "talos_demo: $name exited with status $rc (log $run_dir/$name.log)" >&2
      failed=1
    fi
    unset "pids[$name]"
  done
  fastdds shm clean >/dev/null 2>&1 || true
}

on_signal() {
  echo "talos_demo: interrupted, stopping the graph" >&2
  stop_all
  echo "talos_demo: logs in $run_dir"
  exit 130
}
trap on_signal INT TERM
trap 'stop_all' EXIT

# start, check_alive, wait_for
log_prefix=talos_demo
source "$(dirname "${BASH_SOURCE[0]}")/lib/processes.sh"

phase_wait() {  # a scenario phase: $phase seconds, checking the processes every 0.2 s
  local n=$(awk -v p="$phase" 'BEGIN { printf "%d", p * 5 }') i
  for ((i = 0; i < n; i++)); do check_alive || return 1; sleep 0.2; done
}

# target X,Y,Z: one latched right_hand target, acknowledged by both its readers, the solver and
# hqp-record. Acknowledged by the first one alone, the writer could exit before the recorder had
# discovered it: the recording then lacked the target (seen once: the summary measured the hand
# against the previous target, 0.255 m away, while the hand had reached the new one).
target() {
  echo "talos_demo: right hand target $1"
  "$bin/hqp-target" --task right_hand --position "$1" --wait-matched 2 --timeout 10 \
    >>"$run_dir/hqp-target.log" 2>&1 || { echo "talos_demo: hqp-target failed (see $run_dir/hqp-target.log)" >&2; return 1; }
}

scenario() {
  start hqp-record "$bin/hqp-record" --output "$run_dir/recording.jsonl" \
    --topics robot_state,joint_velocity_command,solver_diagnostics,task_targets
  start hqp_solver "$bin/hqp_solver" --stack "$cfg/talos_stack.json"
  start collision "$bin/collision" --config "$cfg/collision_talos.json"
  wait_for "$run_dir/hqp_solver.log" "stack " 20 || return 1
  wait_for "$run_dir/collision.log" "block '" 20 || return 1
  start robot_state "$bin/robot_state" --config "$cfg/robot_state_talos.json"
  # The graph runs once the solver answers states (it logs the first one).
  wait_for "$run_dir/hqp_solver.log" "robot state received" 20 || return 1
  echo "talos_demo: graph running; right hand to the stack's target [0.30 -0.35 0.95]"
  phase_wait || return 1
  echo "talos_demo: (just behind the table's edge: the collision level stops the fingertips at d_s)"
  target 0.40,-0.25,0.90 || return 1
  phase_wait || return 1
  target 0.35,-0.45,1.05 || return 1
  phase_wait || return 1
}

scenario || failed=1
stop_all
trap - EXIT

if [ -s "$run_dir/recording.jsonl" ]; then
  "$bin/hqp-run-summary" --recording "$run_dir/recording.jsonl" --urdf "$robots/talos_reduced.urdf" \
    --srdf "$robots/talos.srdf" --obstacles "$cfg/obstacles_talos.json" --free-flyer \
    --json "$run_dir/summary.json" | tee "$run_dir/summary.txt" || failed=1
fi
missed=$(grep -h "missed" "$run_dir/robot_state.log" 2>/dev/null | tail -n 1)
[ -n "$missed" ] && echo "  robot_state: $missed"
echo "talos_demo: logs in $run_dir ($(ls "$run_dir" | tr '\n' ' '))"
if [ $failed -ne 0 ]; then
  echo "talos_demo: FAILED (a process failed; see the logs above)" >&2
  exit 1
fi
echo "talos_demo: done"
