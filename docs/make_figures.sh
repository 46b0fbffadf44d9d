#!/usr/bin/env bash
# Makes the figures in docs/ from the current build, so that every picture shows what the code does today:
#   docs/haru-three-quarter.png      gesture snapshot, review quality, three_quarter camera
#   docs/images/quality_presets.png  the home pose at draft, review and final (320x240 each, side by side)
#   docs/review-page.png             the demo render's review.html in headless Chromium at its first stroke
# Usage:
#   docs/make_figures.sh [--gesture BIN]            rewrite the figures
#   docs/make_figures.sh --check [--gesture BIN]    make them in a temporary folder and compare: the snapshots must
#                                                   be byte-identical, the page screenshot an SSIM of at least
#                                                   0.98 (browser text rendering); exit 1 naming what is stale
# Needs ffmpeg and chromium (both installed by ./setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
GESTURE=$ROOT/build/src/cli/gesture
CHECK=0
while (($#)); do
  case "$1" in
    --check) CHECK=1 ;;
    --gesture) GESTURE=$2; shift ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "make_figures.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$GESTURE" ] || { echo "make_figures.sh: no gesture binary at $GESTURE (build first, or pass --gesture)" >&2; exit 2; }
for tool in ffmpeg chromium; do
  command -v "$tool" >/dev/null || { echo "make_figures.sh: $tool is not installed (./setup.sh installs it)" >&2; exit 2; }
done

WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
OUT=$WORK/out
mkdir -p "$OUT/images"
# The shipped demo (setup.sh): one utterance, joy, review quality.
DEMO_TEXT="When I was young, we climbed a huge mountain, and the view from the top was absolutely wonderful."

"$GESTURE" snapshot --quality review --camera three_quarter -o "$OUT/haru-three-quarter.png" >/dev/null
for q in draft review final; do
  "$GESTURE" snapshot --quality "$q" --size 320x240 --camera three_quarter -o "$WORK/qp_$q.png" >/dev/null
done
ffmpeg -loglevel error -y -i "$WORK/qp_draft.png" -i "$WORK/qp_review.png" -i "$WORK/qp_final.png" \
  -filter_complex hstack=inputs=3 "$OUT/images/quality_presets.png"

"$GESTURE" render --text "$DEMO_TEXT" --emotion joy -o "$WORK/demo" >/dev/null 2>"$WORK/render.log" \
  || { cat "$WORK/render.log" >&2; exit 1; }
# The first gesture's stroke as the page marks it: the frame stroke, else the simulated one (ms -> s).
STROKE_S=$("$GESTURE" check "$WORK/demo" | awk 'NR == 3 { ms = ($7 == "-") ? $6 : $7; printf "%.4f", ms / 1000 }')
[ -n "$STROKE_S" ] || { echo "make_figures.sh: the demo render has no gesture to show" >&2; exit 1; }
chromium --headless --no-sandbox --disable-gpu --disable-audio-output --hide-scrollbars --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$WORK/chromium-profile" --virtual-time-budget=4000 --window-size=1200,1760 \
  --screenshot="$WORK/review.png" "file://$WORK/demo/review.html?t=$STROKE_S" >/dev/null 2>&1
ffmpeg -loglevel error -y -i "$WORK/review.png" \
  -vf "split[a][b];[a]palettegen=max_colors=256:stats_mode=full[p];[b][p]paletteuse=dither=none" "$OUT/review-page.png"

FIGURES=(haru-three-quarter.png images/quality_presets.png review-page.png)
if ((CHECK == 0)); then
  for f in "${FIGURES[@]}"; do
    cp "$OUT/$f" "$ROOT/docs/$f.tmp-figures" && mv "$ROOT/docs/$f.tmp-figures" "$ROOT/docs/$f"
    echo "wrote docs/$f"
  done
  exit 0
fi

stale=0
for f in haru-three-quarter.png images/quality_presets.png; do
  if cmp -s "$OUT/$f" "$ROOT/docs/$f"; then echo "current: docs/$f"; else echo "STALE: docs/$f differs from what the build makes"; stale=1; fi
done
ssim=$(ffmpeg -loglevel info -i "$OUT/review-page.png" -i "$ROOT/docs/review-page.png" -lavfi ssim -f null - 2>&1 \
  | sed -n 's/.*All:\([0-9.]*\).*/\1/p' | tail -1)
if [ -n "$ssim" ] && awk -v s="$ssim" 'BEGIN { exit !(s >= 0.98) }'; then
  echo "current: docs/review-page.png (SSIM $ssim)"
else
  echo "STALE: docs/review-page.png (SSIM ${ssim:-n/a} < 0.98 against the demo's review page today)"; stale=1
fi
if ((stale)); then echo "run docs/make_figures.sh to regenerate the figures"; exit 1; fi
