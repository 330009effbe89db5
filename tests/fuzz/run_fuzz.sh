#!/usr/bin/env bash
# Coverage-guided fuzzing with libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer of
#   hlsp   the HLSP problem reader and the HCOD solver (fuzz_hlsp.cpp; seeds: the problems of
#          tests/data/hlsp_examples, one per line, and tests/data/bad_inputs), or
#   stack  hqp_solver's stack file parser (fuzz_stack_config.cpp; seeds: components/config's
#          stack files).
# Not part of the test suite: it needs clang (Debian's clang and libclang-rt-14-dev, not
# dependencies of the build) and runs for as long as it is told. Exit 0 when nothing was found,
# 1 on a finding (its input kept in the output folder, named crash-*, leak-*, timeout-* or
# oom-*), 2 on bad arguments or a missing tool.
#
# usage: tests/fuzz/run_fuzz.sh [--target hlsp|stack] [--seconds S] [--jobs J] [--out DIR]
#   --target T   what to fuzz (default hlsp)
#   --seconds S  fuzzing time, wall clock (default 600)
#   --jobs J     parallel fuzzing processes (default: the number of CPUs)
#   --out DIR    build and corpus folder (default build/fuzz/T); the corpus grows across runs
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
target=hlsp
seconds=600
jobs=$(nproc)
out=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --target) target=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --help|-h) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run_fuzz.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ $target == hlsp || $target == stack ]] || { echo "run_fuzz.sh: --target is hlsp or stack, got '$target'" >&2; exit 2; }
[[ -n $out ]] || out="$root/build/fuzz/$target"
[[ $seconds =~ ^[0-9]+$ && $jobs =~ ^[1-9][0-9]*$ ]] || { echo "run_fuzz.sh: --seconds and --jobs take whole numbers" >&2; exit 2; }
command -v clang++ > /dev/null || { echo "run_fuzz.sh: needs clang++ (apt install clang libclang-rt-14-dev)" >&2; exit 2; }
mkdir -p "$out/corpus" "$out/seeds" "$out/findings"
flags=(-std=c++17 -O1 -g -march=native -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
if [[ $target == hlsp ]]; then
  bin="$out/fuzz_hlsp"
  sources=("$root/tests/fuzz/fuzz_hlsp.cpp" "$root"/solver/src/*.cpp "$root"/solver/src/hcod/*.cpp
           "$root"/solver/src/baselines/*.cpp "$root"/solver/src/io/*.cpp)
  includes=(-DEIGEN_STACK_ALLOCATION_LIMIT=1048576 -I "$root/solver/include" -I "$root/solver/src" -I /usr/include/eigen3)
else
  bin="$out/fuzz_stack_config"
  core="$root/components/hqp_solver/core"
  sources=("$root/tests/fuzz/fuzz_stack_config.cpp" "$core/src/stack_config.cpp" "$root/solver/src/options.cpp")
  includes=(-I "$core/include" -I "$core/src" -I "$root/solver/include" -I "$root/geometry/include"
            -I "$root/components/cli/include" -I /usr/include/eigen3)
fi
if [[ ! -x $bin ]] || [[ -n $(find "${sources[@]}" "$root/solver/include" "$root/components/hqp_solver/core/include" \
                               -newer "$bin" -name '*.[ch]pp' | head -1) ]]; then
  echo "run_fuzz.sh: building $bin (clang++, -O1, ASan + UBSan; the solver takes a few minutes)"
  clang++ "${flags[@]}" "${includes[@]}" "${sources[@]}" -o "$bin"
fi
if [[ $target == hlsp ]]; then
  i=0
  for f in "$root"/tests/data/hlsp_examples/*.jsonl; do
    [[ $f == *.ref.jsonl ]] && continue
    while IFS= read -r line; do
      [[ -n $line ]] && { i=$((i + 1)); printf '%s' "$line" > "$out/seeds/example_$i.json"; }
    done < "$f"
  done
  cp "$root"/tests/data/bad_inputs/* "$out/seeds/"
else
  cp "$root"/components/config/*stack*.json "$out/seeds/"
fi
echo "run_fuzz.sh: $(ls "$out/seeds" | wc -l) seeds, $(ls "$out/corpus" | wc -l) corpus entries, $seconds s, $jobs job(s)"
cd "$out/findings"
rm -f fuzz-*.log
status=0
"$bin" -max_total_time="$seconds" -max_len=30000 -timeout=20 -rss_limit_mb=4096 -jobs="$jobs" -workers="$jobs" \
  "$out/corpus" "$out/seeds" > /dev/null 2>&1 || status=$?
runs=$(cat fuzz-*.log 2>/dev/null | awk '/^Done [0-9]+/ {s += $2} END {print s + 0}')
[[ $runs -gt 0 ]] || runs=$(cat fuzz-*.log 2>/dev/null | awk '/^#[0-9]+/ {n = substr($1, 2)} END {print n + 0}')
findings=$(ls crash-* leak-* timeout-* oom-* 2>/dev/null || true)
if [[ -n $findings || $status -ne 0 ]]; then
  echo "run_fuzz.sh: FINDING after $runs runs (libFuzzer exit $status); inputs in $out/findings:" >&2
  echo "$findings" >&2
  grep -h -B3 -A12 "ERROR: \|runtime error" fuzz-*.log | head -40 >&2 || true
  exit 1
fi
echo "run_fuzz.sh: no finding in $runs runs ($(ls "$out/corpus" | wc -l) corpus entries)"
