#!/usr/bin/env bash
# Renders the plot of every reference scenario (SPEC §8) and of the example replay to PNG
# under docs/images/ (rsvg-convert, Debian librsvg2-bin), so changes to the figures are
# reviewable. Usage: scripts/render-reference-images.sh [LOB_CLI]
set -euo pipefail
cd "$(dirname "$0")/.."
lob="${1:-target/debug/lob-cli}"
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
