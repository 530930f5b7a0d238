#!/usr/bin/env bash
# Renders the plot of every reference scenario (SPEC §8) and of the example replay to PNG
# under docs/images/ (rsvg-convert, Debian librsvg2-bin), so changes to the figures are
# reviewable. Usage: scripts/render-reference-images.sh [LOB_CLI]
set -euo pipefail
cd "$(dirname "$0")/.."
target_dir=$(bash scripts/target-dir.sh)
lob="${1:-$target_dir/debug/lob-cli}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
mkdir -p docs/images
for s in thesis-single thesis-sample thesis-multi thesis-nofly thesis-obstacles \
         paths-straight paths-circle paths-spiral; do
  "$lob" run "scenarios/$s.toml" --out "$out/$s" >/dev/null
  rsvg-convert -w 1200 "$out/$s/plot.svg" -o "docs/images/$s.png"
  echo "docs/images/$s.png"
done
"$lob" replay scenarios/logs/flight-1.csv --epsilon-deg 3 --out "$out/flight-1" >/dev/null
rsvg-convert -w 1200 "$out/flight-1/plot.svg" -o docs/images/replay-flight-1.png
echo docs/images/replay-flight-1.png
# The HTML map of the replay, as headless Chromium shows it.
for s in replay-flight-1:flight-1 thesis-obstacles:thesis-obstacles; do
  name=${s%%:*}; dir=${s##*:}
  chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1200,800 \
    --virtual-time-budget=3000 --screenshot="$(pwd)/docs/images/map-$name.png" \
    "file://$out/$dir/map.html" 2>/dev/null
  echo "docs/images/map-$name.png"
done
