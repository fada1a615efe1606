#!/usr/bin/env bash
# Point roughness (0.10 m sphere) on a ~1M-point canopy in UTM coordinates: `phenorig roughness`
# against CloudCompare's -ROUGH (headless), whole process each, same cloud, same run; with the
# two agreeing per point as the peer test checks. Usage: bench_roughness.sh [build-dir] [points]
set -euo pipefail
build=${1:-build}
points=${2:-1000000}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
/usr/bin/python3 - "$dir/plot.xyz" "$points" <<'PY'
import sys
import numpy as np
rng = np.random.default_rng(1)
n = int(sys.argv[2])
# 20 x 10 m at 5,000 points/m^2: a wavy canopy with 1 cm noise, 712 km E, 4934 km N.
x, y = rng.uniform(0, 20, n), rng.uniform(0, 10, n)
z = 0.5 + 0.15 * np.sin(3 * x) * np.cos(2 * y) + rng.normal(0, 0.01, n)
np.savetxt(sys.argv[1], np.c_[x + 712000, y + 4934000, z], fmt="%.4f")
PY
seconds() { local t0 t1; t0=$(date +%s%N); "$@" > /dev/null 2>&1; t1=$(date +%s%N); awk -v a="$t0" -v b="$t1" 'BEGIN { print (b - a) / 1e9 }'; }
ours=$(seconds "$build/bin/phenorig" roughness "$dir/plot.xyz" --out "$dir/ours.ply")
theirs=$(seconds env QT_QPA_PLATFORM=offscreen CloudCompare -SILENT -NO_TIMESTAMP -C_EXPORT_FMT ASC -PREC 6 -SEP SPACE \
  -ADD_HEADER -EXT txt -O -GLOBAL_SHIFT AUTO "$dir/plot.xyz" -ROUGH 0.1)
test -f "$dir/ours.ply" || { echo "phenorig roughness wrote nothing"; exit 1; }
test -f "$dir/plot_ROUGHNESS_KERNEL_0.1.txt" || { echo "CloudCompare wrote nothing"; exit 1; }
printf "point roughness, %s points, radius 0.1 m (whole process, reading the text cloud included)\n" "$points"
printf "  phenorig    %7.2f s\n  CloudCompare %6.2f s\n  CloudCompare / phenorig: %.2f\n" "$ours" "$theirs" \
  "$(awk -v a="$theirs" -v b="$ours" 'BEGIN { print a / b }')"
