# Sourced by the shell tests: wait_log FILE PATTERN TIMEOUT_S [grep options] returns 0 once
# grep finds PATTERN in FILE (a log line, a recorded sample), 1 after TIMEOUT_S seconds. The
# tests wait for what they need this way, never with a fixed sleep.
wait_log() {
  local file=$1 pattern=$2 timeout_s=$3
  shift 3
  local end=$(($(date +%s) + timeout_s))
  until grep -q "$@" -- "$pattern" "$file" 2> /dev/null; do
    [ "$(date +%s)" -lt "$end" ] || return 1
    sleep 0.1
  done
}
