#!/usr/bin/env bash
# The main job on the simulated rig: build; start rig-sim (the turntable firmware and a GigE
# Vision camera that renders a synthetic soybean on the turning table) and phenorigd; register
# the plant and scan it through the daemon (home, one turn at 1.2 rpm with 36 hardware-triggered
# frames, missing angles re-shot); the daemon's job reconstructs it (COLMAP with the turntable's
# poses, space carving) and measures it; print its canopy parameters next to the plant's ground
# truth.
#   PHENORIG_TIME_SCALE  how much faster than real time the table turns (default 2: a 25 s turn)
#   PHENORIG_PLANT       soybean | cotton | wheat (default soybean), PHENORIG_STAGE (V5), PHENORIG_SEED (1)
#   PHENORIG_OUT         where the database, scans and results go (default demo-out/)
#   PHENORIG_PORT        phenorigd's port (default 8750)
#   PHENORIG_KEEP        1: keep phenorigd and rig-sim running at the end, to look at the scan in the dashboard
set -euo pipefail
cd "$(dirname "$0")/.."
TIME_SCALE=${PHENORIG_TIME_SCALE:-2}
PLANT=${PHENORIG_PLANT:-soybean}
STAGE=${PHENORIG_STAGE:-V5}
SEED=${PHENORIG_SEED:-1}
OUT=${PHENORIG_OUT:-demo-out}
PORT=${PHENORIG_PORT:-8750}
RIG=rigs/sim.toml   # the simulated rig: turntable on tcp://127.0.0.1:1502, camera 1280x1024
export PHENORIG_URL="http://127.0.0.1:$PORT"

tools/install-deps.sh
tools/build.sh rig-sim phenorig phenorigd
tools/web.sh

mkdir -p "$OUT"
plant_id="$PLANT-$STAGE-$SEED"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null || true; done
}
trap cleanup EXIT

echo "== starting rig-sim: a $PLANT at $STAGE (seed $SEED), table at ${TIME_SCALE}x real time"
build/bin/rig-sim --rig "$RIG" --plant "$PLANT" --stage "$STAGE" --seed "$SEED" --time-scale "$TIME_SCALE" \
  --ground-truth "$OUT/ground_truth.json" > "$OUT/rig-sim.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  build/bin/phenorig turntable status --rig "$RIG" > /dev/null 2>&1 && break
  kill -0 "${pids[0]}" 2> /dev/null || { cat "$OUT/rig-sim.log"; exit 1; }
  sleep 0.1
done
cat "$OUT/rig-sim.log"

echo "== starting phenorigd on $PHENORIG_URL (data in $OUT/data, log in $OUT/phenorigd.log)"
build/bin/phenorigd --rig "$RIG" --data "$OUT/data" --listen "127.0.0.1:$PORT" 2> "$OUT/phenorigd.log" &
pids+=($!)
for _ in $(seq 100); do
  build/bin/phenorig status > /dev/null 2>&1 && break
  kill -0 "${pids[1]}" 2> /dev/null || { cat "$OUT/phenorigd.log"; exit 1; }
  sleep 0.1
done

build/bin/phenorig plants add "$plant_id" --genotype "synthetic $PLANT" --stage "$STAGE" 2> /dev/null ||
  echo "($plant_id is registered already)"
echo "== scanning $plant_id through phenorigd; its job reconstructs and measures it"
build/bin/phenorig scan --plant "$plant_id" --wait --json > "$OUT/scan.json"
folder=$(sed -n 's/^  "folder": "\(.*\)",$/\1/p' "$OUT/scan.json")
recon="$OUT/data/$folder/recon"
# The reconstruction's figures, each under its section (recon.json holds them all).
awk -F'"' '/^  "[a-z_]+": \{/ { section = $2 "." } /^  "[a-z_]+": [^{]/ { section = "" }
  /"(images_total|images_registered|points|mean_reprojection_error_px|reference_factor)"/ {
    v = $3; gsub(/[:, ]/, "", v); printf "  %s%s: %s\n", section, $2, v }' "$recon/recon.json"

echo "== canopy parameters against the plant's ground truth"
build/bin/phenorig traits "$recon/plant.ply" --format table --truth "$OUT/ground_truth.json" | tee "$OUT/traits.txt"
echo
echo "scan folder:  $OUT/data/$folder"
echo "plant cloud:  $recon/plant.ply (recon.json beside it)"
echo "scan record:  $OUT/scan.json; all traits: phenorig export traits"
if [ "${PHENORIG_KEEP:-0}" = 1 ]; then
  echo "dashboard:    $PHENORIG_URL/ (Ctrl-C stops phenorigd and rig-sim)"
  wait "${pids[1]}"
else
  echo "dashboard:    $PHENORIG_URL/ while this runs (PHENORIG_KEEP=1 keeps it running)"
fi
