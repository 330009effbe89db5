#!/usr/bin/env bash
# launch_scripts/bench_loop.sh end to end, short: the probe with no graph, then the TALOS graph for
# 3 s measured by hqp-loop-bench with the machine probe beside it (HQP_PROBE_PRIORITY, without
# --rt: nothing of the graph is real-time here), and every process stopped at the end. Not a
# timing check: it checks that each figure of the report is there and counted from samples, and
# that the report's counts agree with each other.
# usage: test_bench_loop.sh DOMAIN BIN_DIR
set -uo pipefail
domain=$1 bin=$2
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
run_dir=$(mktemp -d /tmp/hqp_test_bench_loop.XXXXXX)
trap 'rm -rf "$run_dir"' EXIT
fail() { echo "FAIL: $*" >&2; for f in "$run_dir"/*.log; do echo "--- $f"; tail -20 "$f"; done >&2; exit 1; }

out=$(HQP_BIN_DIR="$bin" HQP_PROBE_PRIORITY=90 bash "$root/launch_scripts/bench_loop.sh" --duration 3 --probe 0.5 \
        --domain "$domain" --run-dir "$run_dir" 2>&1)
rc=$?
echo "$out"
[[ $rc -eq 0 ]] || fail "bench_loop.sh exited $rc"

# The machine alone first: one line per CPU, 500 periods each.
for c in $(seq 0 $(($(nproc) - 1))); do
  grep -q "^bench_loop: no graph, CPU $c: 500 periods of 1000 us: wake-up lateness median" <<< "$out" ||
    fail "no probe line for CPU $c"
done

# The latency table: every row, with samples; about 3000 states and commands in 3 s.
for row in "end-to-end state -> command" "solver cycle (diagnostics)" "of which HQP solve" \
           "transport + wake-ups (e2e - cycle)" "state -> this reader" "collision block (state -> block here)" \
           "state period"; do
  line=$(grep -F -- "$row" <<< "$out" | head -1) || fail "no row '$row'"
  samples=$(awk '{print $NF}' <<< "$line")
  [[ $samples =~ ^[0-9]+$ && $samples -ge 1000 ]] || fail "row '$row': $samples samples"
done
counts=$(grep -E '^  states [0-9]+, commands [0-9]+ \(hold [0-9]+\), unanswered states [0-9]+' <<< "$out") ||
  fail "no counts line"
read -r states commands unanswered late <<< "$(sed -E 's/^  states ([0-9]+), commands ([0-9]+) .*unanswered states ([0-9]+) .*late periods \(> 1.5 T\) ([0-9]+),.*/\1 \2 \3 \4/' <<< "$counts")"
[[ $states -ge 2000 && $states -le 3300 ]] || fail "$states states in a 3 s window at 1 kHz"
[[ $commands -ge 1000 ]] || fail "$commands commands"
missed=$(sed -nE 's/.*missed cycles \(unanswered \+ late\): ([0-9]+)$/\1/p' <<< "$out")
[[ $missed -eq $((unanswered + late)) ]] || fail "missed $missed != unanswered $unanswered + late $late"

# The machine probe beside the graph, and the events' split when there are any.
grep -qE '^  machine probe \(SCHED_FIFO 90, a thread on each of CPUs [0-9,]+ woken every 1000 us, [0-9]+ wake-ups\)' <<< "$out" ||
  fail "no machine-probe line"
if [[ $missed -gt 0 ]]; then
  split=$(grep -E '^  [0-9]+ of the [0-9]+ event\(s\) \([0-9]+ of [0-9]+ misses\) during a stall of the machine probe' <<< "$out") ||
    fail "misses but no split by machine stalls"
  total=$(sed -nE 's/.*\([0-9]+ of ([0-9]+) misses\).*/\1/p' <<< "$split")
  [[ $total -eq $missed ]] || fail "the split counts $total misses, the report $missed"
fi

# Every process stopped, with its exit report.
grep -q "^  robot_state: stopped after [0-9]* cycles" <<< "$out" || fail "no robot_state exit report"
for log in robot_state collision hqp_solver hqp-target; do
  pid=$(grep -oE "^[0-9:.]+ $log\[[0-9]+\]" "$run_dir/$log.log" | head -1 | grep -oE '[0-9]+\]$' | tr -d ']')
  [[ -n $pid ]] || fail "no pid in $log.log"
  ! kill -0 "$pid" 2>/dev/null || fail "$log ($pid) still running after bench_loop.sh"
done
echo "bench_loop.sh: all checks passed"
