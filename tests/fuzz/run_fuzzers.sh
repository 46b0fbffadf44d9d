#!/usr/bin/env bash
# Fuzzes the libFuzzer targets of a GESTURE_FUZZ=ON build (docs/reliability.md), one after another.
#   tests/fuzz/run_fuzzers.sh [--build DIR] [--seconds N] [--corpus DIR] [--jobs J] [TARGET...]
#     --build   the fuzz build folder (default: build-fuzz next to this repository's CMakeLists.txt)
#     --seconds wall time per target (default 600)
#     --corpus  where each target's growing corpus is kept, DIR/<target>/ (default: BUILD/fuzz-corpus); the seeds
#               in BUILD/tests/fuzz/seeds/<target>/ are read, never written
#     --jobs    targets fuzzed at the same time (default 1)
#     TARGET    textgrid timings_json clip library pose sem safetensors model_config vector_cache (default: all)
# Runs under `nice -n ${NICE:-10}`. Per target it prints one line: executions, wall time, corpus size and the
# result; a crash, leak, timeout (> 10 s per input) or memory blow-up (> 1024 MB) leaves its input in
# BUILD/fuzz-artifacts/ and makes the script exit 1. Logs: BUILD/fuzz-logs/<target>.log.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build="$here/../../build-fuzz"
seconds=600
corpus=""
jobs=1
targets=()
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --corpus) corpus=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
build=$(cd "$build" && pwd) || { echo "no fuzz build folder $build (see docs/reliability.md)" >&2; exit 2; }
corpus=${corpus:-$build/fuzz-corpus}
((${#targets[@]})) || targets=(textgrid timings_json clip library pose sem safetensors model_config vector_cache)
mkdir -p "$build/fuzz-logs" "$build/fuzz-artifacts"

# Binary formats: the real seeds are large; mutate inputs of up to 16 KiB.
max_len_of() {
  case "$1" in
    safetensors|vector_cache|textgrid) echo "-max_len=16384" ;;
    *) echo "" ;;
  esac
}

run_one() {
  local t=$1 bin="$build/tests/fuzz/fuzz_$1" log="$build/fuzz-logs/$1.log"
  [ -x "$bin" ] || { echo "$t: not built ($bin)"; return 2; }
  mkdir -p "$corpus/$t"
  local start end rc
  start=$(date +%s.%N)
  # shellcheck disable=SC2046
  nice -n "${NICE:-10}" "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=1024 $(max_len_of "$t") \
    -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$t-" \
    "$corpus/$t" "$build/tests/fuzz/seeds/$t" >"$log" 2>&1
  rc=$?
  end=$(date +%s.%N)
  local execs units
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  units=$(find "$corpus/$t" -type f | wc -l)
  local result="ok"
  ((rc == 0)) || result="FINDING (exit $rc): $(grep -m1 -E 'ERROR: |runtime error|==[0-9]+==|terminate called|Test unit written' "$log" | head -c 200)"
  printf '%s: %s executions in %.0f s, corpus %s files, %s\n' "$t" "${execs:-?}" "$(echo "$end - $start" | bc)" "$units" "$result"
  return $((rc == 0 ? 0 : 1))
}

status=0
pids=()
for t in "${targets[@]}"; do
  if ((jobs > 1)); then
    run_one "$t" &
    pids+=($!)
    if ((${#pids[@]} >= jobs)); then wait "${pids[0]}" || status=1; pids=("${pids[@]:1}"); fi
  else
    run_one "$t" || status=1
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
exit $status
