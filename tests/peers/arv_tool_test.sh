#!/usr/bin/env bash
# arv-tool-0.8, a GigE Vision client nobody here wrote, finds rig-sim's camera on loopback from
# another process and reads its features, including the simulated trigger line.
set -u
command -v arv-tool-0.8 > /dev/null || { echo "FAIL: arv-tool-0.8 is not installed (tools/install-deps.sh installs aravis-tools-cli)"; exit 1; }
rig_sim=$1 xml=$2
work=$(mktemp -d)
port=$((20000 + RANDOM % 20000))
printf '[turntable]\nconnect = "tcp://127.0.0.1:%d"\n[camera]\ndriver = "sim"\n' "$port" > "$work/rig.toml"
"$rig_sim" --rig "$work/rig.toml" --genicam "$xml" --camera-serial PEERTEST > "$work/out" 2>&1 &
pid=$!
# Wait for rig-sim to exit: the next GigE test needs the loopback GVCP port it holds.
trap 'kill $pid 2> /dev/null; wait $pid 2> /dev/null; rm -rf "$work"' EXIT
for _ in $(seq 50); do grep -q "camera" "$work/out" && break; sleep 0.1; done
fail() { echo "FAIL: $*"; cat "$work/out"; exit 1; }
list=$(timeout 20 arv-tool-0.8 2>&1)
echo "$list" | grep -q "Aravis-Fake-PEERTEST (127.0.0.1)" || fail "arv-tool does not list the camera: $list"
features=$(timeout 20 arv-tool-0.8 -n Aravis-Fake-PEERTEST control Width TriggerSource PixelFormat 2>&1)
echo "$features" | grep -q "Width = 512" || fail "Width: $features"
echo "$features" | grep -q "TriggerSource = Line1" || fail "TriggerSource at power-up: $features"
echo "$features" | grep -q "PixelFormat = Mono8" || fail "PixelFormat: $features"
timeout 20 arv-tool-0.8 -n Aravis-Fake-PEERTEST control TriggerSource=Line0 > /dev/null 2>&1
features=$(timeout 20 arv-tool-0.8 -n Aravis-Fake-PEERTEST control TriggerSource 2>&1)
echo "$features" | grep -q "TriggerSource = Line0" || fail "TriggerSource after setting Line0: $features"
echo "arv-tool peer: 1 passed, 0 failed"
