#!/usr/bin/env bash
# The scan's overhead over the table's own turn: a 36-frame scan at the rig's 1.2 rpm through
# phenorigd on rig-sim in real time (time scale 1), against the table's own time for a turn
# (60 s / rpm = 50 s; the peer, exact by construction). Prints the turn (rotation start to the
# last frame, re-shots included) and the whole scan (request to stored: turn, frame writing and
# verification; the table is homed before) as ratios to it. The issue's goal: at most 1.05.
#   bench_turn.sh [build-dir]     (about 70 s; needs the build: tools/build.sh rig-sim phenorig phenorigd)
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${1:-build}
PY=/usr/bin/python3
work=$(mktemp -d)
[ -n "${KEEP:-}" ] && echo "work folder: $work"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null || true; done
  [ -n "${KEEP:-}" ] || rm -rf "$work"
}
trap cleanup EXIT
sed 's|tcp://127.0.0.1:1502|tcp://127.0.0.1:15790|' rigs/sim.toml > "$work/rig.toml"
rpm=$(sed -n 's/^rpm = \([0-9.]*\).*/\1/p' "$work/rig.toml")
url=http://127.0.0.1:18790

"$BUILD/bin/rig-sim" --rig "$work/rig.toml" --plant soybean --stage V5 --time-scale 1 > "$work/rig-sim.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do "$BUILD/bin/phenorig" turntable status --rig "$work/rig.toml" > /dev/null 2>&1 && break; sleep 0.1; done
echo "homing the table (not timed)"
"$BUILD/bin/phenorig" turntable home --rig "$work/rig.toml" > /dev/null
"$BUILD/bin/phenorigd" --rig "$work/rig.toml" --data "$work/data" --listen 127.0.0.1:18790 --sparse none 2> "$work/phenorigd.log" &
pids+=($!)
for _ in $(seq 100); do PHENORIG_URL=$url "$BUILD/bin/phenorig" status > /dev/null 2>&1 && break; sleep 0.1; done
PHENORIG_URL=$url "$BUILD/bin/phenorig" plants add bench-1 --stage V5 > /dev/null

echo "scanning: 36 frames at $rpm rpm in real time"
start=$(date +%s.%N)
id=$(curl -sf -X POST -d '{"plant": "bench-1"}' "$url/api/scans" | $PY -c 'import json,sys; print(json.load(sys.stdin)["id"])')
state=queued
while [ "$state" != stored ] && [ "$state" != failed ]; do
  sleep 0.05
  state=$(curl -sf "$url/api/scans/$id" | $PY -c 'import json,sys; print(json.load(sys.stdin)["state"])')
done
end=$(date +%s.%N)
[ "$state" = stored ] || { echo "the scan failed:"; curl -s "$url/api/scans/$id"; exit 1; }
folder=$(curl -sf "$url/api/scans/$id" | $PY -c 'import json,sys; print(json.load(sys.stdin)["folder"])')

$PY - "$work/data/$folder/scan.json" "$rpm" "$start" "$end" <<'PY'
import json, sys
scan = json.load(open(sys.argv[1]))
rpm, start, end = float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
table = 60.0 / rpm
turn = scan["timings_s"]["turn"] + scan["timings_s"]["reshoot"]
log = scan["trigger_log"]
pairing = scan["pairing"]
pulses = (log[-1]["time_us"] - log[0]["time_us"]) * 1e-6 if len(log) > 1 else 0.0
print(f"table's own turn (60 s / {rpm:g} rpm):   {table:6.2f} s   (peer)")
print(f"first to last trigger (controller clock): {pulses:6.2f} s")
print(f"turn, rotation start to last frame:  {turn:6.2f} s   ratio {turn / table:.3f}  (re-shot: {pairing['reshot']}, incomplete frames: {pairing.get('incomplete_frames', 0)})")
print(f"scan, request to stored:             {end - start:6.2f} s   ratio {(end - start) / table:.3f}  (goal: at most 1.05)")
PY
