#!/bin/bash
# Peak resident memory of `gesture render --quality draft` for a ~10-second and a ~10-minute utterance
# (docs/rendering.md, "Memory"). Not part of ctest: the long render takes about 10 minutes on 2 cores.
#
#   tests/bench/render_memory.sh [GESTURE_BINARY] [OUT_DIR]
#
# Prints one line per render (audio seconds, wall seconds, peak RSS in MB) and the ratio long / short; exits 1
# when the ratio is above 1.2 (the target: memory flat with the clip's length). Needs /usr/bin/time (GNU time).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
gesture="${1:-$root/build/src/cli/gesture}"
out="${2:-$(mktemp -d /tmp/render_memory.XXXXXX)}"
mkdir -p "$out"

paragraph="The robot greets the visitor and points at the door. It nods slowly when the answer is yes. Then it \
shakes its head, because the plan is wrong. We are happy to see you again today. Look over there, at the bright \
red box on the table. I am not sure this will work, but we can try it together. Stop right there and wait for \
me. That is wonderful news for all of us."
short_text="The robot greets the visitor and points at the door. It nods slowly when the answer is yes. Then it \
shakes its head, because the plan is wrong."
long_text=""
for _ in $(seq 1 25); do long_text="$long_text $paragraph"; done  # 1875 words, about 597 s at 160 wpm

measure() {  # name text
  local log="$out/$1.time"
  /usr/bin/time -v "$gesture" render --text "$2" --emotion joy --quality draft -o "$out/$1" \
    > "$out/$1.log" 2> "$log"
  local kb wall audio
  kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$log")
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$log")
  audio=$(grep -o '"duration_ms": *[0-9.]*' "$out/$1/words.json" | head -1 | grep -o '[0-9.]*$')
  printf '%-6s audio %7.1f s  wall %s  peak RSS %6.1f MB\n' "$1" "$(echo "$audio / 1000" | bc -l)" "$wall" \
    "$(echo "$kb / 1024" | bc -l)" >&2
  echo "$kb"
}

short_kb=$(measure short "$short_text")
long_kb=$(measure long "$long_text")
ratio=$(echo "$long_kb / $short_kb" | bc -l)
printf 'long / short peak RSS: %.3f (target <= 1.2); outputs in %s\n' "$ratio" "$out" >&2
[ "$(echo "$ratio <= 1.2" | bc -l)" = 1 ]
