#!/usr/bin/env bash
# The ICRA 2010 humanoid experiment (docs/paper-reproduction.md) on the DDS graph: robot_state
# (1 kHz TALOS simulation, half_sitting) + hqp_solver (components/config/paper_talos_stack.json)
# (+ collision for the self-collision variant) + hqp-record, and the scenario file's target
# schedule sent with hqp-target at step * control_period. The offline runner (build/bin/hqp-paper)
# runs the same scenario in one process for exact timing.
#
# usage: launch_scripts/paper_scenario.sh [--scenario FILE] [--self-collision [--below]]
#                                         [--damper-rows plane|witness]
#                                         [--time-scale X] [--domain N] [--namespace NS]
#                                         [--profile P] [--run-dir DIR]
#   --scenario F      target schedule (default components/config/paper_scenario.json)
#   --self-collision  the self-collision variant (paper_selfcollision_scenario.json, + collision
#                     process with components/config/paper_collision_talos.json)
#   --below           with --self-collision: self-collision below reaching
#   --damper-rows R   with --self-collision: collision's rows, plane (the config's default) or
#                     witness (one J_d row per pair), docs/components.md
#   --time-scale X    wall seconds per scenario second (default 1: 14 s for the paper scenario)
#   --domain, --namespace, --profile: DDS (defaults $HQP_DOMAIN_ID or 0, paper_<pid>, hqp_local)
#   --run-dir D       logs and recording.jsonl (hqp-record) here (default a new /tmp/hqp_paper.XXXXXX)
# Binaries: $HQP_BIN_DIR (default build/bin). Exit status 0, or 1 if a process failed.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${HQP_BIN_DIR:-$root/build/bin}"
cfg="$root/components/config"

scenario="$cfg/paper_scenario.json"
collision=0
below=0
scale=1
domain="${HQP_DOMAIN_ID:-0}"
ns="paper_$$"
profile="${HQP_DDS_PROFILE:-hqp_local}"
run_dir=""
damper_rows=""
while [ $# -gt 0 ]; do
  case "$1" in
    --scenario) scenario="$2"; shift 2 ;;
    --self-collision) collision=1; shift ;;
    --below) below=1; shift ;;
    --damper-rows) damper_rows="$2"; shift 2 ;;
    --time-scale) scale="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --namespace) ns="$2"; shift 2 ;;
    --profile) profile="$2"; shift 2 ;;
    --run-dir) run_dir="$2"; shift 2 ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "paper_scenario: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
if [ $collision -eq 1 ] && [ "$scenario" = "$cfg/paper_scenario.json" ]; then
  if [ $below -eq 1 ]; then scenario="$cfg/paper_selfcollision_below_scenario.json"
  else scenario="$cfg/paper_selfcollision_scenario.json"; fi
fi
command -v jq >/dev/null || { echo "paper_scenario: jq missing" >&2; exit 1; }
needed="robot_state hqp_solver hqp-record hqp-target"
[ $collision -eq 1 ] && needed="$needed collision"
for exe in $needed; do
  [ -x "$bin/$exe" ] || { echo "paper_scenario: $bin/$exe missing (run launch_scripts/build.sh)" >&2; exit 1; }
done
scen_dir="$(cd "$(dirname "$scenario")" && pwd)"
stack="$(jq -r .stack "$scenario")"
case "$stack" in /*) ;; *) stack="$scen_dir/$stack" ;; esac
period=$(jq -r '.control_period // empty' "$scenario")
[ -n "$period" ] || period=$(jq -r '.control_period' "$stack")
steps=$(jq -r '.steps' "$scenario")
[ -n "$run_dir" ] || run_dir="$(mktemp -d /tmp/hqp_paper.XXXXXX)"
mkdir -p "$run_dir"

export HQP_DDS_PROFILES_FILE="$cfg/dds_profiles.xml"
export HQP_DDS_PROFILE="$profile"
export HQP_DOMAIN_ID="$domain"
export HQP_NAMESPACE="$ns"
echo "paper_scenario: $scenario (stack $stack, $steps steps of $period s, time scale $scale)"
echo "paper_scenario: domain $domain, namespace $ns; logs and recording in $run_dir"

declare -A pids=()
target_pids=()
failed=0

stop_all() {
  local name pid
  for pid in "${target_pids[@]}"; do kill -INT "$pid" 2>/dev/null; done
  for name in hqp-record hqp_solver collision robot_state; do
    pid="${pids[$name]:-}"
    [ -n "$pid" ] && kill -INT "$pid" 2>/dev/null
  done
  for name in hqp-record hqp_solver collision robot_state; do
    pid="${pids[$name]:-}"
    [ -n "$pid" ] || continue
    local waited=0
    while kill -0 "$pid" 2>/dev/null && [ $waited -lt 50 ]; do sleep 0.1; waited=$((waited + 1)); done
    if kill -0 "$pid" 2>/dev/null; then
      echo "paper_scenario: $name (pid $pid) did not stop on SIGINT: SIGKILL" >&2
      kill -KILL "$pid" 2>/dev/null
      failed=1
    fi
    wait "$pid" 2>/dev/null
    local rc=$?
    if [ $rc -ne 0 ] && [ $rc -ne 130 ]; then
      echo "paper_scenario: $name exited with status $rc (log $run_dir/$name.log)" >&2
      failed=1
    fi
    unset "pids[$name]"
  done
  for pid in "${target_pids[@]}"; do wait "$pid" 2>/dev/null; done
  target_pids=()
  fastdds shm clean >/dev/null 2>&1 || true
}
trap 'echo "paper_scenario: interrupted" >&2; stop_all; exit 130' INT TERM
trap 'stop_all' EXIT

# start, check_alive, wait_for
log_prefix=paper_scenario
source "$(dirname "${BASH_SOURCE[0]}")/lib/processes.sh"
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }
sleep_until() {  # sleep_until MS: until MS milliseconds after the graph started, checking processes
  local left
  while :; do
    check_alive || return 1
    left=$(( t0_ms + $1 - $(now_ms) ))
    [ "$left" -gt 0 ] || return 0
    [ "$left" -gt 200 ] && left=200
    sleep "$(printf '0.%03d' "$left")"
  done
}
ms_of_step() { awk -v s="$1" -v p="$period" -v k="$scale" 'BEGIN { printf "%d", s * p * k * 1000 + 0.5 }'; }

run() {
  start hqp-record "$bin/hqp-record" --output "$run_dir/recording.jsonl" \
    --topics robot_state,solver_diagnostics,task_targets,joint_velocity_command
  start hqp_solver "$bin/hqp_solver" --stack "$stack"
  wait_for "$run_dir/hqp_solver.log" "stack " 20 || return 1
  sleep 0.2; check_alive || return 1
  if [ $collision -eq 1 ]; then
    start collision "$bin/collision" --config "$cfg/paper_collision_talos.json" ${damper_rows:+--damper-rows "$damper_rows"}
    wait_for "$run_dir/collision.log" "block '" 20 || return 1
  fi
  start robot_state "$bin/robot_state" --config "$cfg/robot_state_talos.json"
  wait_for "$run_dir/hqp_solver.log" "robot state received" 20 || return 1
  t0_ms=$(now_ms)
  echo "paper_scenario: graph running"
  # The schedule: one latched TaskTarget per event, kept alive (a later one replaces it).
  local n i
  n=$(jq '.targets | length' "$scenario")
  for ((i = 0; i < n; i++)); do
    local ev step task pos quat at args
    ev=$(jq -c ".targets[$i]" "$scenario")
    step=$(jq -r .step <<<"$ev"); task=$(jq -r .task <<<"$ev")
    pos=$(jq -r 'if .position then (.position | map(tostring) | join(",")) else "" end' <<<"$ev")
    quat=$(jq -r 'if .quaternion then (.quaternion | map(tostring) | join(",")) else "" end' <<<"$ev")
    at=$(ms_of_step "$step")
    sleep_until "$at" || return 1
    args=(--task "$task")
    [ -n "$pos" ] && args+=(--position "$pos")
    [ -n "$quat" ] && args+=(--orientation "$quat")
    for pid in "${target_pids[@]}"; do kill -INT "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; done
    target_pids=()
    echo "paper_scenario: t = ${at} ms: $task ${pos:+position $pos} ${quat:+orientation $quat}"
    "$bin/hqp-target" "${args[@]}" >>"$run_dir/hqp-target.log" 2>&1 &
    target_pids+=($!)
  done
  sleep_until "$(ms_of_step "$steps")" || return 1
}

run || failed=1
stop_all
trap - EXIT
lines=$(wc -l <"$run_dir/recording.jsonl" 2>/dev/null || echo 0)
echo "paper_scenario: recording $run_dir/recording.jsonl ($lines samples)"
if [ -s "$run_dir/recording.jsonl" ] && command -v python3 >/dev/null; then
  python3 "$root/launch_scripts/paper_recording.py" "$run_dir/recording.jsonl" "$run_dir/graph_steps.csv" \
    && echo "paper_scenario: per-cycle diagnostics in $run_dir/graph_steps.csv"
fi
if [ $failed -ne 0 ]; then
  echo "paper_scenario: FAILED (see the logs in $run_dir)" >&2
  exit 1
fi
echo "paper_scenario: done"
