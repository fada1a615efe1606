#!/usr/bin/env bash
# The dashboard's speed in headless Chromium (Debian's, software GL) against phenorigd on
# loopback: first paint and time to interactive of a plant's page; the 3D view's load and frame
# time for a ~100k- and a ~1M-point cloud, drawn as the server thins it (200,000 points, the
# default) and whole (the peer: the same viewer without the server's thinning); and the API's
# latency alone and under the page's own polling. Usage: bench_dashboard.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
port=19850
dir=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
  rm -rf "$dir"
}
trap cleanup EXIT
tools/npm-ci.sh tests/browser > /dev/null
test -f "$build/web/index.html" || tools/web.sh

# A soybean V5 is about 0.019 m^2 of surface: 200,000 points/m^2 sample it with 3,766 points.
for n in 100000 1000000; do
  "$build/bin/plant-synth" --species soybean --stage V5 --density "$(awk -v n="$n" 'BEGIN { print n / 0.01883 }')" \
    --out "$dir/plant-$n" > /dev/null
done
"$build/bin/browser-seed" "$dir/data" --cloud "BENCH-100k=$dir/plant-100000/plant.ply" \
  --cloud "BENCH-1M=$dir/plant-1000000/plant.ply" > /dev/null
printf '[rig]\nname = "bench"\n[turntable]\nconnect = "tcp://127.0.0.1:19849"\n[camera]\ndriver = "sim"\n[climate]\nsample_interval_s = 0\n' > "$dir/rig.toml"
"$build/bin/phenorigd" --rig "$dir/rig.toml" --data "$dir/data" --listen "127.0.0.1:$port" --web "$build/web" 2> "$dir/phenorigd.log" &
pids+=($!)
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/api/status" > /dev/null && break; sleep 0.1; done
PHENORIG_URL="http://127.0.0.1:$port" PLAYWRIGHT_FROM="$PWD/tests/browser" node tools/bench/dashboard_bench.mjs
