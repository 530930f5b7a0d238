#!/usr/bin/env bash
# Regenerates scenarios/logs/flight-1.csv, a recorded-style DF log, from the simulated
# mission scenarios/logs/flight-1.toml: it runs the mission, then keeps only what a real
# recorder has — time, the sensor's lat/lon, the measured bearing as a true azimuth at the
# sensor (meridian convergence applied), the vehicle heading as an azimuth — and drops the
# simulation truth. Replay it with:
#   cargo run --release -q -p lob-cli -- replay scenarios/logs/flight-1.csv --epsilon-deg 3
set -euo pipefail
cd "$(dirname "$0")/../.."
out=$(mktemp -d)
cargo run --release -q -p lob-cli -- run scenarios/logs/flight-1.toml --out "$out" >/dev/null
python3 - "$out/steps.csv" scenarios/logs/flight-1.csv <<'PY'
import csv, sys
src, dst = sys.argv[1], sys.argv[2]
with open(src) as f, open(dst, "w", newline="") as g:
    g.write("# flight-1: simulated DF flight near Zurich (scenarios/logs/flight-1.toml, seed 11).\n")
    g.write("# time s; lat/lon WGS84 deg; bearing_deg = azimuth (deg clockwise from true north);\n")
    g.write("# heading_deg = vehicle azimuth; sigma 1 deg Gaussian noise with 8% outliers.\n")
    w = csv.writer(g, lineterminator="\n")
    w.writerow(["time", "lat", "lon", "bearing_deg", "heading_deg", "sigma_deg"])
    for r in csv.DictReader(f):
        w.writerow([f"{float(r['time_s']):.1f}", f"{float(r['lat_deg']):.7f}",
                    f"{float(r['lon_deg']):.7f}", f"{float(r['bearing_azimuth_deg']):.2f}",
                    f"{float(r['heading_azimuth_deg']):.1f}", "1.0"])
PY
rm -rf "$out"
echo "wrote scenarios/logs/flight-1.csv"
