#!/usr/bin/env bash
# hqp-timer-probe runs its periods and reports them: 300 periods of 1 ms in 0.3 s, the summary
# line with lateness figures and the missed count, one line per event (as many as it names, up
# to 12), exit 0. Not a timing check: how many periods this machine misses is what it measures.
# usage: test_timer_probe.sh BIN_DIR
set -euo pipefail
out=$("$1/hqp-timer-probe" --duration 0.3 --period-us 1000 2>&1) || { echo "FAIL: exit $?: $out" >&2; exit 1; }
echo "$out"
summary=$(grep '^hqp-timer-probe: 300 periods of 1000 us: wake-up lateness median' <<< "$out") ||
  { echo "FAIL: no summary line for 300 periods" >&2; exit 1; }
events=$(sed -n 's/.*period(s) missed (> T\/2 late) in \([0-9]*\) event(s)$/\1/p' <<< "$summary")
[[ -n $events ]] || { echo "FAIL: no event count in: $summary" >&2; exit 1; }
listed=$(grep -c '^  at .* missed over .* ms, woken up to .* ms late$' <<< "$out" || true)
want=$((events < 12 ? events : 12))
[[ $listed -eq $want ]] || { echo "FAIL: $events event(s) counted, $listed listed" >&2; exit 1; }
echo "hqp-timer-probe: all checks passed"
