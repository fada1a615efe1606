#!/usr/bin/env bash
# The scan's overhead over the table's own turn: a 36-frame scan at the rig's 1.2 rpm through
# phenorigd on rig-sim in real time (time scale 1), against the table's own time for a turn
# (60 s / rpm = 50 s; the peer, exact by construction). Prints the turn (rotation start to the
# last frame, re-shots included) and the whole scan (request to stored: turn, frame writing and
# verification; the table is homed before) as ratios to it (goal: at most 1.05). Then the same
# scan again under 200+ API requests a second (wrk, tests/integration/data/api_load.lua), and
# the loaded turn's ratio to the unloaded one (goal: within 2 %).
#   bench_turn.sh [build-dir]     (about 2.5 min; needs the build: tools/build.sh rig-sim phenorig phenorigd)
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

# One scan through the API; prints "SECONDS FOLDER" (request to stored).
scan() {
  local start end id state folder
  start=$(date +%s.%N)
  id=$(curl -sf -X POST -d '{"plant": "bench-1"}' "$url/api/scans" | $PY -c 'import json,sys; print(json.load(sys.stdin)["id"])')
  state=queued
  while [ "$state" != stored ] && [ "$state" != failed ]; do
    sleep 0.05
    state=$(curl -sf "$url/api/scans/$id" | $PY -c 'import json,sys; print(json.load(sys.stdin)["state"])')
  done
  end=$(date +%s.%N)
  [ "$state" = stored ] || { echo "the scan failed:" >&2; curl -s "$url/api/scans/$id" >&2; exit 1; }
  folder=$(curl -sf "$url/api/scans/$id" | $PY -c 'import json,sys; print(json.load(sys.stdin)["folder"])')
  echo "$($PY -c "print($end - $start)") $work/data/$folder"
}

echo "scanning: 36 frames at $rpm rpm in real time"
read -r quiet_s quiet_folder < <(scan)
echo "scanning again under API load (wrk: 5 connections, a request each 20 ms)"
wrk -t1 -c5 -d75s -s tests/integration/data/api_load.lua "$url" > "$work/wrk.log" 2>&1 &
wrk_pid=$!
pids+=($wrk_pid)
sleep 1
read -r loaded_s loaded_folder < <(scan)
kill -INT "$wrk_pid" 2> /dev/null || true
wait "$wrk_pid" 2> /dev/null || true

$PY - "$rpm" "$quiet_folder/scan.json" "$quiet_s" "$loaded_folder/scan.json" "$loaded_s" "$work/wrk.log" <<'PY'
import json, re, sys
rpm = float(sys.argv[1])
table = 60.0 / rpm
def report(name, path, seconds):
    scan = json.load(open(path))
    turn = scan["timings_s"]["turn"] + scan["timings_s"]["reshoot"]
    pairing = scan["pairing"]
    print(f"{name}: turn {turn:6.2f} s (ratio to the table's {table:.2f} s: {turn / table:.3f}; re-shot {pairing['reshot']}, "
          f"incomplete {pairing.get('incomplete_frames', 0)}), request to stored {seconds:6.2f} s (ratio {seconds / table:.3f}; goal 1.05)")
    return turn
quiet = report("unloaded   ", sys.argv[2], float(sys.argv[3]))
loaded = report("under load ", sys.argv[4], float(sys.argv[5]))
m = re.search(r"requests=(\d+) duration_us=(\d+) status_errors=(\d+) socket_errors=(\d+)", open(sys.argv[6]).read())
if m:
    n, us, status, sock = map(int, m.groups())
    print(f"API load: {n / (us * 1e-6):.0f} requests/s, {status} error responses, {sock} socket errors")
print(f"loaded turn / unloaded turn: {loaded / quiet:.3f}  (goal: within 2 %)")
PY
