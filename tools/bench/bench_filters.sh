#!/usr/bin/env bash
# Speed of the trait engine's building blocks against Open3D 0.16 (python3-open3d) and PCL 1.13
# (pcl-tools), whole process each (read the file, compute, write the result), on one shuffled
# cloud of about a million points, all measured in this one run on this machine. Then the 24
# canopy parameters on a 1M- and a 100k-point cloud, with peak memory. Prints ratios; a ratio
# above 1 means phenorig was faster.
#
#   tools/bench/bench_filters.sh [build-dir]      (needs the build, pcl-tools, python3-open3d)
set -euo pipefail
build=${1:-build}
bin=$(cd "$build/bin" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
command -v pcl_outlier_removal > /dev/null || { echo "pcl-tools is not installed (apt-get install pcl-tools)"; exit 2; }
/usr/bin/python3 -c 'import open3d' 2> /dev/null || { echo "python3-open3d is not installed"; exit 2; }

# A plant on a pot on a table with its reference sphere, sampled to about 1M points. Each point
# picks its triangle at random, so the file order is already shuffled.
"$bin/plant-synth" --species soybean --stage R4 --seed 1 --density 1500000 --noise 0.0005 --out "$work/synth" > /dev/null
cloud="$work/synth/scene.ply"
pcl_ply2pcd -format 1 "$cloud" "$work/cloud.pcd" > /dev/null 2>&1
points=$(head -c 400 "$cloud" | sed -n 's/^element vertex //p')
echo "cloud: $points points (plant-synth soybean R4 scene), $(nproc) cores"

# run CMD... : prints "seconds peak_kb" of the whole process ("failed" if it failed).
run() {
  if /usr/bin/time -o "$work/time" -f '%e %M' "$@" > /dev/null 2>&1; then cat "$work/time"; else echo "failed -"; fi
}
# An Open3D whole process: read, the given statement (leaving the result in q), write.
o3d() {
  printf 'import open3d as o3d, numpy as np\np = o3d.io.read_point_cloud("%s")\n%s\no3d.io.write_point_cloud("%s", q)\n' \
    "$cloud" "$1" "$work/o3d.ply" > "$work/o3d.py"
  run /usr/bin/python3 "$work/o3d.py"
}

printf '\n%-30s %10s %10s %10s %10s %10s\n' "operation" "phenorig_s" "open3d_s" "pcl_s" "open3d/us" "pcl/us"
line() {  # name ours open3d pcl
  local us=$2 them=$3 pcl=$4
  local r1 r2
  r1=$(awk -v a="$them" -v b="$us" 'BEGIN { if (a + 0 > 0 && b + 0 > 0) printf "%.2f", a / b; else printf "-" }')
  r2=$(awk -v a="$pcl" -v b="$us" 'BEGIN { if (a + 0 > 0 && b + 0 > 0) printf "%.2f", a / b; else printf "-" }')
  printf '%-30s %10s %10s %10s %10s %10s\n' "$1" "$us" "$them" "$pcl" "$r1" "$r2"
}
secs() { echo "$1" | awk '{ print $1 }'; }

us=$(run "$bin/phenorig" filter sor "$cloud" "$work/out.ply" --k 20 --std-ratio 2.0)
them=$(o3d 'q, ind = p.remove_statistical_outlier(21, 2.0)')  # Open3D counts the point itself
pcl=$(run pcl_outlier_removal "$work/cloud.pcd" "$work/pcl.pcd" -method statistical -mean_k 20 -std_dev_mul 2.0)
line "sor k20 2sigma" "$(secs "$us")" "$(secs "$them")" "$(secs "$pcl")"

us=$(run "$bin/phenorig" filter normals "$cloud" "$work/out.ply" --k 20)
them=$(o3d 'p.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(20)); q = p')
pcl=$(run pcl_normal_estimation "$work/cloud.pcd" "$work/pcl.pcd" -k 20)
line "normals k20" "$(secs "$us")" "$(secs "$them")" "$(secs "$pcl")"

us=$(run "$bin/phenorig" cluster dbscan "$cloud" "$work/out.ply" --eps 0.01 --min-points 10)
them=$(o3d 'l = np.array(p.cluster_dbscan(eps=0.01, min_points=10)); q = p')
# PCL has no DBSCAN; its Euclidean cluster extraction is the nearest tool.
pcl=$(run pcl_cluster_extraction "$work/cloud.pcd" "$work/pcl.pcd" -tolerance 0.01 -min 10 -max 100000000)
line "dbscan eps1cm 10 (pcl: eucl.)" "$(secs "$us")" "$(secs "$them")" "$(secs "$pcl")"

us=$(run "$bin/phenorig" cluster euclidean "$cloud" "$work/out.ply" --tolerance 0.01 --min-size 10)
line "euclidean 1cm" "$(secs "$us")" "-" "$(secs "$pcl")"

us=$(run "$bin/phenorig" filter voxel "$cloud" "$work/out.ply" --size 0.01)
them=$(o3d 'q = p.voxel_down_sample(0.01)')
pcl=$(run pcl_voxel_grid "$work/cloud.pcd" "$work/pcl.pcd" -leaf 0.01,0.01,0.01)
line "voxel 1cm" "$(secs "$us")" "$(secs "$them")" "$(secs "$pcl")"

# The 24 canopy parameters, on the plant alone, at two sizes.
"$bin/plant-synth" --species soybean --stage R6 --seed 2 --density 12000000 --out "$work/big" > /dev/null
"$bin/plant-synth" --species soybean --stage R6 --seed 2 --density 1200000 --out "$work/small" > /dev/null
echo
# A dense canopy shell (a dome of 1M points, 3 mm thick), the shape whose hull and minimum box
# cost the most: most points near the hull.
/usr/bin/python3 - "$work/dome/plant.ply" <<'PY'
import numpy as np, os, sys
rng = np.random.default_rng(1)
n = 1000000
u = rng.normal(size=(n, 3)); u /= np.linalg.norm(u, axis=1)[:, None]; u[:, 2] = np.abs(u[:, 2])
p = (u * (0.3 + rng.normal(scale=0.003, size=n))[:, None]).astype(np.float32)
os.makedirs(os.path.dirname(sys.argv[1]), exist_ok=True)
with open(sys.argv[1], "wb") as f:
    f.write(f"ply\nformat binary_little_endian 1.0\nelement vertex {n}\nproperty float x\nproperty float y\nproperty float z\nend_header\n".encode())
    f.write(p.tobytes())
PY
for size in big small dome; do
  n=$(head -c 400 "$work/$size/plant.ply" | sed -n 's/^element vertex //p')
  r=$(run "$bin/phenorig" traits "$work/$size/plant.ply")
  printf 'canopy parameters, %-6s %8s points: %6.2f s, peak %5d MB (goal: %s)\n' "$size" "$n" "$(secs "$r")" \
    "$(( $(echo "$r" | awk '{ print $2 }') / 1024 ))" "$([ "$size" = small ] && echo '< 0.5 s' || echo '< 5 s')"
done
