#!/usr/bin/env bash
# Scan-to-traits time for one 36-frame 1280x1024 scan on this machine, stage by stage: COLMAP
# features, matching and triangulation with the turntable's poses, silhouettes, carving, scaling,
# the plant crop, then the 24 canopy parameters. The peer, measured in the same run on the same
# frames: COLMAP's own way without poses (all-pairs matching and the incremental mapper, as
# `phenorig recon --images` runs it), the usual route when a rig's poses are not used. The
# goal is 5 minutes on 2 cores (a plant a week for 2,000 plants on one machine); the soybean rig paper needed about 22 minutes for 36.
#   bench_scan_to_traits.sh [build-dir]       (about 8 min; the scan itself is not timed here)
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${1:-build}
PY=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "cores: $(nproc); scanning a soybean V5 on rig-sim (not timed)"
tools/sim-scan.sh "$BUILD" soybean V5 1 "$work" 15810

t0=$(date +%s.%N)
"$BUILD/bin/phenorig" recon --scan "$work/scan" --sparse colmap > "$work/recon.log" 2>&1 || { cat "$work/recon.log"; exit 1; }
t1=$(date +%s.%N)
"$BUILD/bin/phenorig" traits "$work/scan/recon/plant.ply" --format json > "$work/traits.json"
t2=$(date +%s.%N)
echo "peer: COLMAP without the poses on the same frames"
"$BUILD/bin/phenorig" recon --images "$work/scan/images" --out "$work/peer" > "$work/peer.log" 2>&1 || { cat "$work/peer.log"; exit 1; }
t3=$(date +%s.%N)

$PY - "$work" "$t0" "$t1" "$t2" "$t3" <<'PY'
import json, sys
work, t0, t1, t2, t3 = sys.argv[1], *map(float, sys.argv[2:])
ours = json.load(open(work + "/scan/recon/recon.json"))
peer = json.load(open(work + "/peer/recon.json"))
t = ours["timings_s"]
rows = [("features", t["colmap"]["features"]), ("matching", t["colmap"]["matching"]),
        ("triangulation", t["colmap"]["triangulation"]), ("silhouettes", t["silhouettes"]), ("carving", t["carving"]),
        ("scaling", t["scaling"]), ("plant crop", t["plant"]), ("traits", t2 - t1)]
for name, s in rows:
    print(f"  {name:<14} {s:7.1f} s")
total = (t1 - t0) + (t2 - t1)
print(f"  {'total':<14} {total:7.1f} s   (goal 300 s; the soybean rig paper: about 1320 s)")
pt = peer["timings_s"]["colmap"]
sparse = t["colmap"]["features"] + t["colmap"]["matching"] + t["colmap"]["triangulation"]
peer_sparse = pt["features"] + pt["matching"] + pt["mapping"]
print(f"peer, COLMAP without poses: features {pt['features']:.1f} s, matching {pt['matching']:.1f} s, mapping {pt['mapping']:.1f} s"
      f" ({peer['images_registered']}/{peer['images_total']} registered)")
print(f"sparse stage: ours {sparse:.1f} s, peer {peer_sparse:.1f} s, ratio {peer_sparse / sparse:.2f} (above 1: ours faster)")
PY
