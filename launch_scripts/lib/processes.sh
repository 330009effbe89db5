# Process bookkeeping shared by the launch scripts (sourced, not run).
# The caller declares:  declare -A pids=(); failed=0; run_dir=DIR; log_prefix=NAME
# start NAME ARGS...      runs ARGS in the background, stdout and stderr to $run_dir/NAME.log
# check_alive             fails (and sets failed=1) when one of the started processes died
# wait_for FILE PATTERN S polls a log for PATTERN for at most S seconds, failing early if a process died

start() {
  local name="$1"; shift
  "$@" >"$run_dir/$name.log" 2>&1 &
  pids[$name]=$!
}

check_alive() {
  local name
  for name in "${!pids[@]}"; do
    if ! kill -0 "${pids[$name]}" 2>/dev/null; then
      wait "${pids[$name]}" 2>/dev/null
      echo "$log_prefix: $name died (status $?); its log: $run_dir/$name.log" >&2
      tail -n 5 "$run_dir/$name.log" >&2
      unset "pids[$name]"
      failed=1
      return 1
    fi
  done
}

wait_for() {
  local file="$1" pattern="$2" timeout="$3" t=0
  while ! grep -q -- "$pattern" "$file" 2>/dev/null; do
    check_alive || return 1
    [ $t -ge $((timeout * 10)) ] && { echo "$log_prefix: timeout waiting for '$pattern' in $file" >&2; return 1; }
    sleep 0.1; t=$((t + 1))
  done
}
