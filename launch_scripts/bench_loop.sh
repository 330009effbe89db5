#!/usr/bin/env bash
# The TALOS graph at 1 kHz (robot_state + collision + hqp_solver, latest-sample mode) for
# --duration seconds (default 60) while the right-hand target alternates between two points
# every 2 s, measured by hqp-loop-bench (end-to-end latency state -> command, solver / transport /
# collision shares, missed cycles), plus robot_state's own missed-cycle count.
#
# usage: launch_scripts/bench_loop.sh [--duration S] [--domain N] [--profile P] [--run-dir DIR]
#   --profile P   hqp_local (default: SHM + UDP 127.0.0.1), hqp_udp_loopback or hqp_shm_only
# Binaries: $HQP_BIN_DIR (default build/bin). Exit 1 if a process failed.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${HQP_BIN_DIR:-$root/build/bin}"
cfg="$root/components/config"
duration=60
domain="${HQP_DOMAIN_ID:-110}"
profile="${HQP_DDS_PROFILE:-hqp_local}"
run_dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --profile) profile="$2"; shift 2 ;;
    --run-dir) run_dir="$2"; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "bench_loop: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$run_dir" ] || run_dir="$(mktemp -d /tmp/hqp_bench_loop.XXXXXX)"
mkdir -p "$run_dir"
export HQP_DDS_PROFILES_FILE="$cfg/dds_profiles.xml" HQP_DDS_PROFILE="$profile"
export HQP_DOMAIN_ID="$domain" HQP_NAMESPACE="bench_$$"
echo "bench_loop: domain $domain, namespace bench_$$, profile $profile, $(nproc) CPU(s); logs in $run_dir"

pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null
  done
  wait 2>/dev/null
  fastdds shm clean >/dev/null 2>&1 || true
}
trap 'cleanup; exit 130' INT TERM
trap cleanup EXIT

"$bin/hqp_solver" --stack "$cfg/talos_stack.json" >"$run_dir/hqp_solver.log" 2>&1 & pids+=($!)
"$bin/collision" --config "$cfg/collision_talos.json" >"$run_dir/collision.log" 2>&1 & pids+=($!)
"$bin/robot_state" --config "$cfg/robot_state_talos.json" >"$run_dir/robot_state.log" 2>&1 & rs_pid=$!; pids+=($rs_pid)
(
  i=0
  while :; do
    if [ $((i % 2)) -eq 0 ]; then t=0.40,-0.25,0.90; else t=0.30,-0.35,0.95; fi
    "$bin/hqp-target" --task right_hand --position $t --wait-matched 1 --timeout 10 >>"$run_dir/hqp-target.log" 2>&1
    sleep 2; i=$((i + 1))
  done
) & pids+=($!)

"$bin/hqp-loop-bench" --duration "$duration" --rate 1000 | tee "$run_dir/bench.txt"
rc=${PIPESTATUS[0]}
kill "${pids[3]}" 2>/dev/null    # the target loop
kill -TERM "$rs_pid" 2>/dev/null
for _ in $(seq 50); do kill -0 "$rs_pid" 2>/dev/null || break; sleep 0.1; done
echo "  robot_state: $(grep -h "stopped after" "$run_dir/robot_state.log" | sed 's/.*stopped/stopped/')"
exit $rc
