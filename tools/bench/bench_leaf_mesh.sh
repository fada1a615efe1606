#!/usr/bin/env bash
# Leaf areas from Poisson meshes: phenorig's (PCL's Poisson, its surface trimmed to where the
# leaf's points lie all round, the edge given back) against Open3D 0.16's screened Poisson
# trimmed the usual way (vertices under a quantile of density dropped: 0.05 unless given), on the same
# leaves of plant-synth plants, each leaf taken by its own labels, in the same run. Prints each
# method's seconds per leaf and its area against the true one (mean ratio, and leaves within
# 10 %).
#
#   tools/bench/bench_leaf_mesh.sh [build-dir] [open3d-density-quantile]
set -euo pipefail
build=${1:-build}
quantile=${2:-0.05}  # Open3D: vertices under this quantile of density are dropped
bin=$(cd "$build/bin" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%s cores\n\n' "$(nproc)"
printf '%-16s %-9s %6s %-9s %12s %10s %10s\n' "plant" "density" "leaves" "method" "s_per_leaf" "mean_ratio" "within_10%"
for plant in "soybean V3" "cotton V6" "wheat V5" "maize V5"; do
  set -- $plant
  for density in 200000 50000; do
    out="$work/$1$2$density"
    mkdir -p "$out/leaves"
    "$bin/plant-synth" --species "$1" --stage "$2" --seed 1 --density "$density" --no-reference --out "$out" > /dev/null
    "$bin/bench_leaf_mesh" "$out/plant.ply" "$out/ground_truth.json" "$out/leaves" > "$out/phenorig.jsonl"
    /usr/bin/python3 - "$out" "$1 $2" "$density" "$quantile" <<'PY'
import json, sys, time
import numpy as np
import open3d as o3d
out, plant, density = sys.argv[1], sys.argv[2], sys.argv[3]
QUANTILE = float(sys.argv[4])
ours = [json.loads(line) for line in open(f"{out}/phenorig.jsonl")]
o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
theirs = []
for leaf in ours:
    points = np.loadtxt(f"{out}/leaves/leaf_{leaf['instance']}.xyz").reshape(-1, 3)
    start = time.perf_counter()
    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    area = 0.0
    if len(points) >= 20:
        pcd.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(12))
        pcd.orient_normals_consistent_tangent_plane(12)
        mesh, dens = o3d.geometry.TriangleMesh.create_from_point_cloud_poisson(pcd, depth=max(leaf["depth"], 5))
        dens = np.asarray(dens)
        mesh.remove_vertices_by_mask(dens < np.quantile(dens, QUANTILE))
        area = mesh.get_surface_area()
    theirs.append((area, time.perf_counter() - start))
def row(method, areas, seconds):
    ratios = [a / l["truth_m2"] for a, l in zip(areas, ours)]
    within = sum(abs(r - 1) <= 0.10 for r in ratios)
    print("%-16s %-9s %6d %-9s %12.4f %10.3f %7d/%d" % (plant, density, len(ours), method, sum(seconds) / len(ours), sum(ratios) / len(ratios), within, len(ours)))
row("phenorig", [l["area_m2"] for l in ours], [l["seconds"] for l in ours])
row("open3d", [a for a, _ in theirs], [s for _, s in theirs])
PY
  done
done
