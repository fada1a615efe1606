#!/usr/bin/env bash
# Organs and every per-leaf trait of a plant-synth plant at about 100k and 1M points: phenorig
# against the wheat paper's octree connected components merged by topology (Duan et al. 2016;
# octree_baseline) and PCL 1.13's region growing on normals and curvature, on
# the same clouds in the same run, whole process each, with peak memory and each method's
# leaf-instance F-score against the plant's own labels.
#
#   tools/bench/bench_organs.sh [build-dir] [species] [stage]
set -euo pipefail
build=${1:-build}
species=${2:-cotton}
stage=${3:-V6}
bin=$(cd "$build/bin" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The plant's surface area from a first sample, then the densities for the two sizes.
"$bin/plant-synth" --species "$species" --stage "$stage" --seed 1 --density 100000 --no-reference --out "$work/probe" > /dev/null
area=$(python3 -c "import json; print(json.load(open('$work/probe/ground_truth.json'))['surface_area_m2'])")
printf '%s %s, surface %.4f m2, %s cores\n\n' "$species" "$stage" "$area" "$(nproc)"
printf '%-20s %9s %9s %9s %7s %8s\n' "method" "points" "seconds" "peak_MB" "leaves" "F"
for target in 100000 1000000; do
  density=$(python3 -c "print(int($target / $area))")
  "$bin/plant-synth" --species "$species" --stage "$stage" --seed 1 --density "$density" --no-reference --out "$work/p$target" > /dev/null
  for method in phenorig octree-baseline pcl-region-growing; do
    /usr/bin/time -o "$work/time" -f '%M' "$bin/bench_organs" "$method" "$work/p$target/plant.ply" "$species" > "$work/out.json"
    python3 -c "
import json; j = json.load(open('$work/out.json')); kb = int(open('$work/time').read().split()[-1])
print('%-20s %9d %9.2f %9.0f %7s %8.3f' % (j['method'], j['points'], j['seconds'], kb / 1024, '%d/%d' % (j['leaves'], j['truth_leaves']), j['f_score']))"
  done
done
