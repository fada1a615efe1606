#!/usr/bin/env bash
# `phenorig plots` on a large synthetic field: 50M points (by default) over 100 plots of 3 x 4 m
# on a 10 x 10 grid in UTM zone 14N, rows 0.76 m apart inside each plot, written as LAS 1.2 with
# a 1 mm scale; the whole run's wall time and peak memory (GNU time), and the per-plot progress
# it prints, read whole and plot by plot (--plot-by-plot), and how far the two readings' plots
# differ. There is no peer: no Debian package clips plots from a LAS. Usage:
# bench_plots.sh [build-dir] [points]
set -euo pipefail
build=${1:-build}
points=${2:-50000000}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
/usr/bin/python3 - "$dir" "$points" <<'PY'
import json, struct, sys
import numpy as np
out, n = sys.argv[1], int(sys.argv[2])
rng = np.random.default_rng(2)
x, y = rng.uniform(0, 40, n), rng.uniform(0, 50, n)
soil = 0.02 * x + 0.03 * np.sin(0.5 * x) * np.cos(0.4 * y)
px, py = np.mod(x, 4.0), np.mod(y, 5.0)
in_plot = (px > 0.5) & (px < 3.5) & (py > 0.5) & (py < 4.5)
canopy = in_plot & (np.abs(np.mod(px - 0.5, 0.76) - 0.38) < 0.2)
z = soil + np.where(canopy, 0.45 + 0.03 * np.sin(40 * y) * np.cos(30 * x), 0.0) + rng.normal(0, 0.004, n)
records = np.zeros(n, dtype=[("x", "<i4"), ("y", "<i4"), ("z", "<i4"), ("intensity", "<u2"), ("flags", "u1"),
                             ("class", "u1"), ("angle", "i1"), ("user", "u1"), ("source", "<u2")])
records["x"], records["y"], records["z"] = np.round(x * 1000), np.round(y * 1000), np.round((z + 200) * 1000)
records["flags"] = 0x11  # return 1 of 1
header = bytearray(227)
header[0:4], header[24], header[25] = b"LASF", 1, 2
struct.pack_into("<HII", header, 94, 227, 227, 0)
struct.pack_into("<BHI5I", header, 104, 0, 20, n, n, 0, 0, 0, 0)
struct.pack_into("<3d3d", header, 131, 0.001, 0.001, 0.001, 712000.0, 4934000.0, 0.0)
struct.pack_into("<6d", header, 179, 712040.0, 712000.0, 4934050.0, 4934000.0, 201.0, 199.0)
with open(f"{out}/field.las", "wb") as f:
    f.write(header)
    f.write(records.tobytes())
plots = [{"type": "Feature", "properties": {"plot": f"P{i:02d}{j:02d}", "genotype": f"G{(10 * i + j) % 7}"},
          "geometry": {"type": "Polygon", "coordinates": [[[712000.5 + 4 * i + dx, 4934000.5 + 5 * j + dy]
                                                           for dx, dy in ((0, 0), (3, 0), (3, 4), (0, 4), (0, 0))]]}}
         for i in range(10) for j in range(10)]
json.dump({"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32614"}},
           "features": plots}, open(f"{out}/plots.geojson", "w"))
PY
printf "phenorig plots: %s points, 100 plots (the LAS names no CRS: --crs states it)\n" "$points"
for mode in whole plot-by-plot; do
  flag=$([ "$mode" = plot-by-plot ] && echo --plot-by-plot || echo --max-points-whole=1e12)
  echo "$mode:"
  /usr/bin/time -f "  wall %e s, peak %M KB" "$build/bin/phenorig" plots "$dir/field.las" --plots "$dir/plots.geojson" \
    --crs EPSG:32614 --drop-border-rows --voxel 0.04 $flag > "$dir/$mode.csv" 2> "$dir/log"
  grep -E "^read|^ground|^plot by plot|^plot P0000|^plot P0909|wall" "$dir/log"
  printf "  %s rows written\n" "$(($(wc -l < "$dir/$mode.csv") - 1))"
done
# The two readings' plots side by side: each plot's ground differs only where the whole field's
# cloth and the plot's own (with its margin) part.
/usr/bin/python3 - "$dir" <<'PY'
import csv, sys
whole, parts = (list(csv.DictReader(open(f"{sys.argv[1]}/{m}.csv"))) for m in ("whole", "plot-by-plot"))
for key in ("canopy_roughness", "height_m", "cover"):
    d = [abs(float(a[key]) - float(b[key])) / max(abs(float(a[key])), 1e-9) for a, b in zip(whole, parts) if a[key] and b[key]]
    print(f"  {key}: plot by plot against whole, largest relative difference {max(d):.4f} over {len(d)} plots")
PY
