#!/usr/bin/env bash
# One scan of a synthetic plant on the simulated rig, without the daemon: start rig-sim on its own
# port, home and turn with `phenorig acquire`, stop rig-sim. Used by the accuracy report and the
# scan-to-traits benchmark.
#   sim-scan.sh BUILD_DIR SPECIES STAGE SEED OUT_DIR [PORT]
# Writes OUT_DIR/scan/ (the scan folder), OUT_DIR/ground_truth.json, OUT_DIR/rig.toml and logs.
# PHENORIG_RIG: another rig file to scan with (default rigs/sim.toml; its turntable port is replaced).
# PHENORIG_RIG_SIM_ARGS: more options for rig-sim (e.g. --no-reference --backdrop-rgb 12,12,14 --noise 3).
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 5 ] || { echo "usage: $0 BUILD_DIR SPECIES STAGE SEED OUT_DIR [PORT]" >&2; exit 2; }
build=$1 species=$2 stage=$3 seed=$4 out=$5 port=${6:-15800}
mkdir -p "$out"
sed "s|tcp://127.0.0.1:1502|tcp://127.0.0.1:$port|" "${PHENORIG_RIG:-rigs/sim.toml}" > "$out/rig.toml"
"$build/bin/rig-sim" --rig "$out/rig.toml" --plant "$species" --stage "$stage" --seed "$seed" --time-scale 2 \
  --camera-serial "SIMSCAN-$port" --ground-truth "$out/ground_truth.json" ${PHENORIG_RIG_SIM_ARGS:-} > "$out/rig-sim.log" 2>&1 &
sim=$!
trap 'kill $sim 2> /dev/null || true; wait $sim 2> /dev/null || true' EXIT
for _ in $(seq 100); do
  "$build/bin/phenorig" turntable status --rig "$out/rig.toml" > /dev/null 2>&1 && break
  kill -0 $sim 2> /dev/null || { cat "$out/rig-sim.log" >&2; exit 1; }
  sleep 0.1
done
rm -rf "$out/scan"
"$build/bin/phenorig" acquire --rig "$out/rig.toml" --camera "Aravis-Fake-SIMSCAN-$port" --out "$out/scan" \
  --plant "$species-$stage-$seed" --stage "$stage" > "$out/acquire.log" 2>&1 || { cat "$out/acquire.log" >&2; exit 1; }
