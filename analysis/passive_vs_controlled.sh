#!/usr/bin/env bash
# The comparison the paper argues for: passive 3D walking over the real slope against the controlled
# system over the virtual slope and the energy-feedback gain. Writes out/passive_map/ and
# out/controlled_map/ (CSV, JSON, PNG, SVG; the controlled map also with its bifurcation curves,
# boundaries.json/.csv). Usage: bash analysis/passive_vs_controlled.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build}/stridemap"
"$bin" stability-map data/passive_3d.yaml --x ground.slope:0.005:0.06:12 --y model.m2:5:15:3 \
  --out out/passive_map --plot
"$bin" stability-map data/controlled_spline.yaml --x control.energy_feedback.virtual_slope:-0.02:0.06:9 \
  --y control.energy_feedback.zeta:1:25:7 --out out/controlled_map --plot --boundaries
