#!/usr/bin/env bash
# Accuracy of the whole path on the simulated rig, over plants of different species and stages:
# each is scanned on rig-sim (36 frames, 2x real time), reconstructed by carving with the
# turntable's poses, measured, and compared with its ground truth (computed from its mesh).
# Prints one row per plant, then the mean absolute error of each column; the last three columns
# are how far the cloud lies from the plant's mesh (median and 95th percentile, in mm) and the
# median angle between its normals and the mesh's.
#   accuracy-report.sh [BUILD_DIR] [OUT_DIR]      (about 1 min per plant on 2 cores)
#   PHENORIG_PLANTS  "species:stage:seed ..." (default: five plants, three species)
#   PHENORIG_SPARSE  recon's --sparse (default none: COLMAP checks the poses, it does not change
#                    the carved cloud; set auto to include it)
#   PHENORIG_RECON_ARGS  more options for `phenorig recon`
#   PHENORIG_RIG     the rig file to scan with (default rigs/sim.toml: 0.97 mm a pixel at the plant)
#   PHENORIG_REUSE_SCANS=1  reconstruct the scans already in OUT_DIR instead of scanning again
#                    (to compare reconstruction settings on the same frames)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-accuracy-out}
plants=${PHENORIG_PLANTS:-"soybean:V3:1 soybean:V5:2 soybean:R2:3 cotton:V4:1 wheat:V3:1"}
PY=/usr/bin/python3
mkdir -p "$out"
rows=()
for p in $plants; do
  IFS=: read -r species stage seed <<< "$p"
  dir="$out/$species-$stage-$seed"
  echo "== $species $stage seed $seed" >&2
  if [[ "${PHENORIG_REUSE_SCANS:-0}" == 1 && -f "$dir/scan/scan.json" ]]; then
    rm -rf "$dir/scan/recon"
  else
    tools/sim-scan.sh "$build" "$species" "$stage" "$seed" "$dir"
  fi
  "$build/bin/phenorig" recon --scan "$dir/scan" --sparse "${PHENORIG_SPARSE:-none}" ${PHENORIG_RECON_ARGS:-} > "$dir/recon.log" 2>&1 ||
    { cat "$dir/recon.log" >&2; exit 1; }
  "$build/bin/phenorig" traits "$dir/scan/recon/plant.ply" --format json > "$dir/traits.json"
  # The cloud against the plant's own mesh (plant-synth makes the same plant from the same seed).
  "$build/bin/plant-synth" --species "$species" --stage "$stage" --seed "$seed" \
    --distance-of "$dir/scan/recon/plant.ply" > "$dir/surface.json"
  rows+=("$dir")
done
$PY - "${rows[@]}" <<'PY'
import json, sys
cols = [("height mm", "plant_height_m", "mm"), ("length mm", "plant_length_m", "mm"), ("width mm", "plant_width_m", "mm"),
        ("hull vol %", "convex_hull_volume_m3", "%"), ("top area %", "top_convex_hull_area_m2", "%"),
        ("side area %", "side_convex_hull_area_m2", "%")]
print(f"{'plant':<18}" + "".join(f"{c[0]:>12}" for c in cols) + f"{'scale %':>10}{'frames':>8}"
      + f"{'surf med mm':>13}{'p95 mm':>8}{'normal deg':>11}")
sums = [0.0] * (len(cols) + 1)
surface_sums = [0.0, 0.0, 0.0]
for d in sys.argv[1:]:
    truth = json.load(open(d + "/ground_truth.json"))
    got = json.load(open(d + "/traits.json"))
    recon = json.load(open(d + "/scan/recon/recon.json"))
    line = f"{d.split('/')[-1]:<18}"
    for k, (_, key, unit) in enumerate(cols):
        err = got[key] - truth[key]
        v = 1000 * err if unit == "mm" else 100 * err / truth[key]
        sums[k] += abs(v)
        line += f"{v:>+12.1f}"
    scale = 100 * recon["scale"].get("disagreement", float("nan"))
    sums[-1] += abs(scale)
    line += f"{scale:>10.2f}{recon['images_registered']:>5}/{recon['images_total']}"
    surface = json.load(open(d + "/surface.json"))
    figures = [1000 * surface["median_m"], 1000 * surface["p95_m"], surface["normal_median_deg"]]
    surface_sums = [a + b for a, b in zip(surface_sums, figures)]
    line += f"{figures[0]:>13.2f}{figures[1]:>8.2f}{figures[2]:>11.1f}"
    print(line)
n = len(sys.argv) - 1
print(f"{'mean |error|':<18}" + "".join(f"{s / n:>12.1f}" for s in sums[:-1]) + f"{sums[-1] / n:>10.2f}" + " " * 8
      + f"{surface_sums[0] / n:>13.2f}{surface_sums[1] / n:>8.2f}{surface_sums[2] / n:>11.1f}")
PY
