#!/usr/bin/env bash
# Fuzzes the libFuzzer targets of a GESTURE_FUZZ=ON build (docs/reliability.md), one after another.
#   tests/fuzz/run_fuzzers.sh [--build DIR] [--seconds N] [--runs N] [--max-len N] [--corpus DIR] [--jobs J] [--merge]
#                             [TARGET...]
#     --build   the fuzz build folder (default: build-fuzz next to this repository's CMakeLists.txt)
#     --seconds wall time per target (default 600; with --runs, the most it may take: 0 = no limit)
#     --runs    stop each target after N executions (libFuzzer -runs; a nightly job: --runs 10000000 --seconds 0)
#     --max-len the longest input in bytes for every target (default: 4096 for wav, 16384 for the others); the
#               10 M campaigns use 4096, the longest input the committed corpus keeps
#     --corpus  where each target's growing corpus is kept, DIR/<target>/ (default: BUILD/fuzz-corpus); the seeds
#               in BUILD/tests/fuzz/seeds/<target>/ are read, never written
#     --jobs    targets fuzzed at the same time (default 1)
#     --merge   after fuzzing (or alone, with --seconds 0 and no --runs: only merging), minimise the corpus, the
#               committed one and the seeds into tests/fuzz/corpus/<target>/ (libFuzzer -merge=1 by edge coverage
#               into a fresh folder that then replaces it): the inputs the replay test fuzz_replay.<target> runs
#     TARGET    the fuzz_* programs of BUILD/tests/fuzz (default: all of them)
# Runs under `nice -n ${NICE:-10}`. Per target it prints one line: executions, wall time, corpus size and the
# result; a crash, leak, timeout (> 10 s per input) or memory blow-up (> 1024 MB) leaves its input in
# BUILD/fuzz-artifacts/ and makes the script exit 1. Logs: BUILD/fuzz-logs/<target>.log.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build="$here/../../build-fuzz"
seconds=600
corpus=""
jobs=1
runs=""
max_len=""
merge=0
targets=()
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --corpus) corpus=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --merge) merge=1; shift ;;
    --max-len) max_len=$2; shift 2 ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
build=$(cd "$build" && pwd) || { echo "no fuzz build folder $build (see docs/reliability.md)" >&2; exit 2; }
corpus=${corpus:-$build/fuzz-corpus}
if ! ((${#targets[@]})); then
  for bin in "$build"/tests/fuzz/fuzz_*; do
    name=$(basename "$bin")
    [ -x "$bin" ] && [ "$name" != fuzz_make_seeds ] && targets+=("${name#fuzz_}")
  done
fi
committed="$here/corpus"
mkdir -p "$build/fuzz-logs" "$build/fuzz-artifacts"
# Leaks inside third-party libraries not built with the sanitizers, each listed with its reason.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$here/../sanitizers/lsan.supp:print_suppressions=0}

# Inputs are capped: the real seeds of the binary formats and TextGrid run to 100 KB, and a parser's cost is
# linear in its input, so longer inputs find nothing new and only slow every execution. JSON and text readers get
# 16 KiB (a clip, a request body, a manifest of a few hundred lines), WAV 4 KiB (the header and chunk walk).
max_len_of() {
  [ -n "$max_len" ] && { echo "-max_len=$max_len"; return; }
  case "$1" in
    wav) echo "-max_len=4096" ;;
    *) echo "-max_len=16384" ;;
  esac
}

run_one() {
  local t=$1 bin="$build/tests/fuzz/fuzz_$1" log="$build/fuzz-logs/$1.log"
  [ -x "$bin" ] || { echo "$t: not built ($bin)"; return 2; }
  mkdir -p "$corpus/$t"
  local start end rc
  start=$(date +%s.%N)
  local limits=()
  ((seconds > 0)) && limits+=(-max_total_time="$seconds")
  [ -n "$runs" ] && limits+=(-runs="$runs")
  local inputs=("$corpus/$t" "$build/tests/fuzz/seeds/$t")
  [ -d "$committed/$t" ] && inputs+=("$committed/$t")
  rc=0
  if ((seconds > 0)) || [ -n "$runs" ]; then
    # the first folder is written to; the committed corpus and the seeds are only read
    # shellcheck disable=SC2046
    nice -n "${NICE:-10}" "$bin" "${limits[@]}" -timeout=10 -rss_limit_mb=1024 $(max_len_of "$t") \
      -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$t-" "${inputs[@]}" >"$log" 2>&1
    rc=$?
  fi
  if ((merge && rc == 0)); then
    local fresh="$build/fuzz-merge/$t" staged="$build/fuzz-merge/$t.in"
    rm -rf "$fresh" "$staged" && mkdir -p "$fresh" "$staged"
    # Only inputs of up to 4 KiB are committed (the repository's corpus stays small; the large real seeds are
    # replayed from their own files), and only edges count (-use_counters=0: one input per new edge, not per hit
    # count).
    find "${inputs[@]}" -maxdepth 1 -type f -size -4097c -exec cp -t "$staged" {} + 2>/dev/null
    # shellcheck disable=SC2046
    nice -n "${NICE:-10}" "$bin" -merge=1 -use_counters=0 -timeout=10 -rss_limit_mb=1024 $(max_len_of "$t") \
      -artifact_prefix="$build/fuzz-artifacts/$t-" "$fresh" "$staged" >>"$log" 2>&1
    rc=$?
    if ((rc == 0)); then
      rm -rf "${committed:?}/$t" && mkdir -p "$committed" && mv "$fresh" "$committed/$t"
    fi
  fi
  end=$(date +%s.%N)
  local execs units
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  units=$(find "$corpus/$t" -type f | wc -l)
  ((merge)) && units="$units, committed $(find "$committed/$t" -type f 2>/dev/null | wc -l)"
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
    if ((${#pids[@]} >= jobs)); then
      # the next target starts as soon as any running one ends (bash 5.1: wait -n -p)
      finished=""
      wait -n -p finished "${pids[@]}" || status=1
      left=()
      for p in "${pids[@]}"; do [ "$p" != "$finished" ] && left+=("$p"); done
      pids=("${left[@]}")
    fi
  else
    run_one "$t" || status=1
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
exit $status
