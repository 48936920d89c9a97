#!/usr/bin/env bash
# The analysis scripts make their figures from the command line's outputs. Usage: plots_test.sh BIN SRC
set -eu
bin="$1"; src="$2"; tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$bin" simulate "$src/data/controlled_spline.yaml" --steps 4 --out "$tmp/sim" >/dev/null
/usr/bin/python3 "$src/analysis/plot_phase.py" "$tmp/sim" >/dev/null
"$bin" analyze "$src/data/compass_gait.yaml" --json > "$tmp/report.json"
/usr/bin/python3 "$src/analysis/plot_multipliers.py" "$tmp/report.json" >/dev/null
for f in sim/trajectory_phase.png sim/trajectory_torques.svg report_multipliers.png; do
  [ -s "$tmp/$f" ] || { echo "missing $f"; exit 1; }
done
echo "3 passed, 0 failed"
