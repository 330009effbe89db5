#!/usr/bin/env bash
# The TALOS graph at 1 kHz (robot_state + collision + hqp_solver, latest-sample mode) for
# --duration seconds (default 60) while the right-hand target alternates between two points
# every 2 s, measured by hqp-loop-bench (end-to-end latency state -> command, solver / transport /
# collision shares, missed cycles), plus robot_state's own missed-cycle count. First, with no
# graph running, hqp-timer-probe on every CPU at once: the periods an empty 1 kHz loop misses on
# this machine, the floor under the graph's missed cycles. With --rt, during the graph's run too:
# hqp-loop-bench runs one probe thread per CPU at SCHED_FIFO 90, above every process of the graph
# (HQP_PROBE_PRIORITY to change it, 0: none; set, it also runs the probe without --rt), and says of
# each missed-cycle event whether a probe stalled meanwhile (the machine did not run a thread above
# the whole graph: the machine's miss).
#
# usage: launch_scripts/bench_loop.sh [--duration S] [--probe S] [--domain N] [--profile P]
#                                     [--run-dir DIR] [--rt] [--mlockall]
#   --probe S     seconds of hqp-timer-probe before the graph (default 10; 0: none)
#   --profile P   hqp_local (default: UDP on 127.0.0.1), hqp_udp_loopback or hqp_shm_only
#   --rt          real-time scheduling: every process gets --rt-priority (SCHED_FIFO): robot_state
#                 80, hqp_solver 70, hqp-loop-bench 65 (below the solver it measures), collision 60 (HQP_RT_PRIORITIES="RS BENCH
#                 SOLVER COLLISION" to change them, 0: that process not real-time); each process logs whether it was set, and this
#                 script prints each process's policy (a refusal is a warning, the run goes on)
#   --mlockall    with --rt: every process also locks its memory (mlockall)
# Binaries: $HQP_BIN_DIR (default build/bin). Exit 1 if a process failed.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${HQP_BIN_DIR:-$root/build/bin}"
cfg="$root/components/config"
duration=60
probe=10
domain="${HQP_DOMAIN_ID:-110}"
profile="${HQP_DDS_PROFILE:-hqp_local}"
run_dir=""
rt=0
mlock=0
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --probe) probe="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --profile) profile="$2"; shift 2 ;;
    --run-dir) run_dir="$2"; shift 2 ;;
    --rt) rt=1; shift ;;
    --mlockall) mlock=1; shift ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "bench_loop: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$run_dir" ] || run_dir="$(mktemp -d /tmp/hqp_bench_loop.XXXXXX)"
mkdir -p "$run_dir"
export HQP_DDS_PROFILES_FILE="$cfg/dds_profiles.xml" HQP_DDS_PROFILE="$profile"
export HQP_DOMAIN_ID="$domain" HQP_NAMESPACE="bench_$$"
echo "bench_loop: domain $domain, namespace bench_$$, profile $profile, $(nproc) CPU(s); logs in $run_dir"
echo "bench_loop: load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"

# Real-time options per process (empty without --rt).
rt_rs=() rt_bench=() rt_solver=() rt_coll=() machine_probe=()
if [ "$rt" = 1 ]; then
  read -r p_rs p_bench p_solver p_coll <<<"${HQP_RT_PRIORITIES:-80 65 70 60}"
  extra=()
  [ "$mlock" = 1 ] && extra=(--mlockall)
  rt_flags() { if [ "$1" -gt 0 ]; then echo "--rt-priority $1 ${extra[*]}"; fi; }   # 0: not real-time
  read -r -a rt_rs <<<"$(rt_flags "$p_rs")"
  read -r -a rt_bench <<<"$(rt_flags "$p_bench")"
  read -r -a rt_solver <<<"$(rt_flags "$p_solver")"
  read -r -a rt_coll <<<"$(rt_flags "$p_coll")"
  if ! chrt -f 1 true 2>/dev/null; then
    echo "bench_loop: WARNING: --rt asked but SCHED_FIFO cannot be set here ($(id -un), needs root," \
         "CAP_SYS_NICE or RLIMIT_RTPRIO); the processes will log the refusal and run with the default scheduler" >&2
  fi
  echo "bench_loop: --rt: SCHED_FIFO robot_state $p_rs, hqp-loop-bench $p_bench, hqp_solver $p_solver," \
       "collision $p_coll$([ "$mlock" = 1 ] && echo ", mlockall"); RT throttling" \
       "$(cat /proc/sys/kernel/sched_rt_runtime_us 2>/dev/null)/$(cat /proc/sys/kernel/sched_rt_period_us 2>/dev/null) us"
fi

if [ -n "${HQP_PROBE_PRIORITY:-}" ]; then
  machine_probe=(--probe-priority "$HQP_PROBE_PRIORITY")
elif [ "$rt" = 1 ]; then
  machine_probe=(--probe-priority 90)
fi

# The machine alone: one probe per CPU, at robot_state's priority (the graph's highest).
if [ "$probe" != 0 ]; then
  probe_rt=()
  [ "$rt" = 1 ] && probe_rt=("${rt_rs[@]}")
  probe_pids=()
  for c in $(seq 0 $(($(nproc) - 1))); do
    taskset -c "$c" "$bin/hqp-timer-probe" --duration "$probe" "${probe_rt[@]}" >"$run_dir/probe_cpu$c.txt" 2>&1 &
    probe_pids+=($!)
  done
  for p in "${probe_pids[@]}"; do wait "$p" || echo "bench_loop: hqp-timer-probe failed (see $run_dir)" >&2; done
  for c in $(seq 0 $(($(nproc) - 1))); do
    grep -v "INFO\|WARN" "$run_dir/probe_cpu$c.txt" | sed "1s/^hqp-timer-probe:/bench_loop: no graph, CPU $c:/; 2,\$s/^/  /"
  done
fi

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

"$bin/hqp_solver" --stack "$cfg/talos_stack.json" "${rt_solver[@]}" >"$run_dir/hqp_solver.log" 2>&1 & pids+=($!)
"$bin/collision" --config "$cfg/collision_talos.json" "${rt_coll[@]}" >"$run_dir/collision.log" 2>&1 & pids+=($!)
"$bin/robot_state" --config "$cfg/robot_state_talos.json" "${rt_rs[@]}" >"$run_dir/robot_state.log" 2>&1 & rs_pid=$!; pids+=($rs_pid)
# One writer for the whole run, as a robot's target source would be: a new hqp-target per target
# made every process of the graph discover (and then lose) a participant every 2 s, work done in
# their threads at the graph's priorities, which is not what this benchmark measures.
"$bin/hqp-target" --task right_hand --position 0.40,-0.25,0.90 --alternate-position 0.30,-0.35,0.95 --every 2 \
  >"$run_dir/hqp-target.log" 2>&1 & pids+=($!)

# What the kernel says of each process's policy (an --rt refusal shows here too).
( sleep 3
  for e in "hqp_solver ${pids[0]}" "collision ${pids[1]}" "robot_state $rs_pid"; do
    set -- $e
    echo "bench_loop: $1 scheduling: $(chrt -p "$2" 2>&1 | sed 's/.*: //' | paste -sd' ')" >&2
  done ) &
"$bin/hqp-loop-bench" --duration "$duration" --rate 1000 "${rt_bench[@]}" "${machine_probe[@]}" | tee "$run_dir/bench.txt"
rc=${PIPESTATUS[0]}
echo "bench_loop: load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
kill "${pids[3]}" 2>/dev/null    # the target writer
for p in "$rs_pid" "${pids[0]}" "${pids[1]}"; do kill -TERM "$p" 2>/dev/null; done
for p in "$rs_pid" "${pids[0]}" "${pids[1]}"; do
  for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
done
echo "  robot_state: $(grep -h "stopped after" "$run_dir/robot_state.log" | sed 's/.*stopped/stopped/')"
echo "  hqp_solver: $(grep -h "cycle timing" "$run_dir/hqp_solver.log" | sed 's/.*cycle timing/cycle timing/')"
grep -h "real-time scheduling\|memory locked\|memory NOT" "$run_dir"/*.log | sed 's/^/  /'
exit $rc
