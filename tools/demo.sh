#!/usr/bin/env bash
# The main job on the simulated rig: build; start rig-sim (the turntable firmware and a GigE
# Vision camera that renders a synthetic soybean on the turning table); scan the plant (home, one
# turn at 1.2 rpm with 36 hardware-triggered frames, missing angles re-shot); reconstruct it by
# space carving with the turntable's poses; measure its canopy parameters and print them next to
# the plant's ground truth.
#   PHENORIG_TIME_SCALE  how much faster than real time the table turns (default 2: a 25 s turn)
#   PHENORIG_PLANT       soybean | cotton | wheat (default soybean), PHENORIG_STAGE (V5), PHENORIG_SEED (1)
#   PHENORIG_OUT         where the scan, cloud and results go (default demo-out/)
set -euo pipefail
cd "$(dirname "$0")/.."
TIME_SCALE=${PHENORIG_TIME_SCALE:-2}
PLANT=${PHENORIG_PLANT:-soybean}
STAGE=${PHENORIG_STAGE:-V5}
SEED=${PHENORIG_SEED:-1}
OUT=${PHENORIG_OUT:-demo-out}
RIG=rigs/sim.toml   # the simulated rig: turntable on tcp://127.0.0.1:1502, camera 1280x1024

tools/install-deps.sh
tools/build.sh rig-sim phenorig

mkdir -p "$OUT"
plant_id="$PLANT-$STAGE-$SEED"
scan="$OUT/scans/$plant_id/$(date -u +%Y-%m-%d)_1"
rm -rf "$scan"
echo "== starting rig-sim: a $PLANT at $STAGE (seed $SEED), table at ${TIME_SCALE}x real time"
build/bin/rig-sim --rig "$RIG" --plant "$PLANT" --stage "$STAGE" --seed "$SEED" --time-scale "$TIME_SCALE" \
  --ground-truth "$OUT/ground_truth.json" > "$OUT/rig-sim.log" 2>&1 &
sim=$!
trap 'kill $sim 2> /dev/null || true; wait $sim 2> /dev/null || true' EXIT
for _ in $(seq 100); do
  build/bin/phenorig turntable status --rig "$RIG" > /dev/null 2>&1 && break
  kill -0 $sim 2> /dev/null || { cat "$OUT/rig-sim.log"; exit 1; }
  sleep 0.1
done
cat "$OUT/rig-sim.log"

echo "== scanning: one turn, 36 frames on the trigger line"
build/bin/phenorig acquire --rig "$RIG" --out "$scan" --plant "$plant_id" --stage "$STAGE"
kill $sim 2> /dev/null || true
wait $sim 2> /dev/null || true
trap - EXIT

echo "== reconstructing: silhouettes, space carving at 2 mm, reference-object check"
build/bin/phenorig recon --scan "$scan"

echo "== canopy parameters against the plant's ground truth"
build/bin/phenorig traits "$scan/recon/plant.ply" --format table --truth "$OUT/ground_truth.json" | tee "$OUT/traits.txt"
echo
echo "scan folder:  $scan"
echo "plant cloud:  $scan/recon/plant.ply (recon.json beside it)"
echo "ground truth: $OUT/ground_truth.json"
