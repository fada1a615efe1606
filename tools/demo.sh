#!/usr/bin/env bash
# The main job on the simulated rig: build, start the turntable controller's simulation, home the
# table, turn once at 1.2 rpm with 36 camera trigger pulses, and print every pulse.
# (The camera, reconstruction and trait stages join this script as they land.)
set -euo pipefail
cd "$(dirname "$0")/.."
TIME_SCALE=${PHENORIG_TIME_SCALE:-5}   # 5x real time: the 50 s turn takes 10 s
PORT=${PHENORIG_SIM_PORT:-1502}        # rigs/sim.toml connects here

tools/install-deps.sh
tools/build.sh turntable-sim phenorig

echo "== starting turntable-sim on 127.0.0.1:$PORT at ${TIME_SCALE}x real time"
build/bin/turntable-sim --modbus-tcp "127.0.0.1:$PORT" --time-scale "$TIME_SCALE" &
sim=$!
trap 'kill $sim 2> /dev/null || true' EXIT
for _ in $(seq 50); do
  build/bin/phenorig turntable status --connect "tcp://127.0.0.1:$PORT" > /dev/null 2>&1 && break
  sleep 0.1
done
rig=rigs/sim.toml
[ "$PORT" = 1502 ] || rig=""
connect=(--connect "tcp://127.0.0.1:$PORT")
[ -n "$rig" ] && connect=(--rig "$rig")

build/bin/phenorig turntable status "${connect[@]}"
echo "== homing"
build/bin/phenorig turntable home "${connect[@]}"
echo "== one turn at 1.2 rpm, 36 trigger pulses"
build/bin/phenorig turntable rotate --turns 1 --rpm 1.2 --triggers 36 "${connect[@]}"
