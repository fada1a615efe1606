#!/usr/bin/env bash
# Reprocessing stored scans through phenorigd: the local backend against the Slurm backend (a
# single-node cluster of Debian's slurmctld, slurmd and munge started here, as the tests do),
# the same N scans each, one job at a time on both, so that what differs is the way through the
# backend. Each job reports its own time ("job: done in S s" in its log); the rest of the wall
# time, per job, is the backend's and the daemon's overhead: submission to start, end to stored.
# Prints both and the ratio of the wall times.
#   bench_reprocess.sh [build-dir]    (N=20 scans; SPARSE=none|auto: COLMAP's sparse stage in the
#                                      jobs, none by default: about 15 s a job on 2 cores, auto
#                                      about 90 s; needs root for the cluster, and the build)
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
BUILD=$(realpath "${1:-build}")
N=${N:-20}
SPARSE=${SPARSE:-none}
PY=/usr/bin/python3
work=$(mktemp -d)
cluster=/tmp/phenorig-slurm-bench-$$
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null || true; done
  bash tests/support/slurm_cluster.sh stop "$cluster" > /dev/null 2>&1 || true
  rm -rf "$cluster"
  [ -n "${KEEP:-}" ] || rm -rf "$work"
}
trap cleanup EXIT

echo "starting a single-node Slurm cluster"
bash tests/support/slurm_cluster.sh start "$cluster" 16947 > "$work/cluster.log" 2>&1 || { cat "$work/cluster.log"; exit 1; }
export SLURM_CONF=$cluster/slurm.conf
{
  sed 's|tcp://127.0.0.1:1502|tcp://127.0.0.1:15791|' rigs/sim.toml
  printf '\n[jobs]\nbackend = "local"\ncpus = 2\nmemory_mb = 900\nslots = 1\ncluster_phenorig = "%s"\n' "$BUILD/bin/phenorig"
} > "$work/rig.toml"
url=http://127.0.0.1:18792
export PHENORIG_URL=$url
"$BUILD/bin/rig-sim" --rig "$work/rig.toml" --plant soybean --stage V5 --time-scale 2 > "$work/rig-sim.log" 2>&1 &
pids+=($!)
"$BUILD/bin/phenorigd" --rig "$work/rig.toml" --data "$work/data" --listen 127.0.0.1:18792 --sparse "$SPARSE" 2> "$work/phenorigd.log" &
pids+=($!)
for _ in $(seq 100); do "$BUILD/bin/phenorig" status > /dev/null 2>&1 && break; sleep 0.1; done
"$BUILD/bin/phenorig" plants add bench-1 --stage V5 > /dev/null
echo "scanning one plant (rig-sim, 36 frames) and measuring it"
"$BUILD/bin/phenorig" scan --plant bench-1 --wait > /dev/null
# N stored scans: the one taken, and copies of its frames as scans of their own.
$PY - "$work/data" "$N" << 'EOF'
import shutil, sqlite3, sys
data, n = sys.argv[1], int(sys.argv[2])
db = sqlite3.connect(data + "/database.sqlite")
row = db.execute("SELECT plant_id, stage, folder, images_planned, images_taken, created_utc FROM scans WHERE state = 'stored'").fetchone()
for k in range(1, n):
    folder = row[2] + "-copy%d" % k
    shutil.copytree(data + "/" + row[2], data + "/" + folder, ignore=shutil.ignore_patterns("recon", "reprocess-*"))
    db.execute("INSERT INTO scans (plant_id, stage, folder, state, reason, images_planned, images_taken, created_utc, updated_utc) "
               "VALUES (?, ?, ?, 'stored', '', ?, ?, ?, ?)", (row[0], row[1], folder, row[3], row[4], row[5], row[5]))
db.commit()
EOF

# Re-runs every stored scan on BACKEND; prints "WALL_S JOBS_S": the wall time from the request
# to the last result stored, and the sum of the jobs' own times.
rerun() {
  local backend=$1 start end
  start=$(date +%s.%N)
  "$BUILD/bin/phenorig" reprocess --backend "$backend" --wait --timeout 7200 > "$work/reprocess-$backend.log"
  end=$(date +%s.%N)
  local own
  own=$($PY - "$work/data" "$backend" << 'EOF'
import glob, json, re, sqlite3, sys
data, backend = sys.argv[1], sys.argv[2]
db = sqlite3.connect(data + "/database.sqlite")
total = 0.0
for (spec,) in db.execute("SELECT spec FROM jobs WHERE backend = ? AND state = 'done' AND spec LIKE '%reprocess-%'", (backend,)):
    log = open(json.loads(spec)["log"]).read()
    total += sum(float(s) for s in re.findall(r"job: done in ([0-9.]+) s", log))
print(total)
EOF
)
  echo "$($PY -c "print($end - $start)") $own"
}

echo "reprocessing $N scans on the local backend"
read -r local_wall local_own < <(rerun local)
echo "reprocessing $N scans on the Slurm backend"
read -r slurm_wall slurm_own < <(rerun slurm)
$PY - "$N" "$local_wall" "$local_own" "$slurm_wall" "$slurm_own" << 'EOF'
import sys
n = int(sys.argv[1]); lw, lo, sw, so = map(float, sys.argv[2:])
print("| backend | wall s | jobs' own s | per job s | overhead per job s |")
print("|---|---|---|---|---|")
print("| local | %.1f | %.1f | %.2f | %.2f |" % (lw, lo, lw / n, (lw - lo) / n))
print("| slurm | %.1f | %.1f | %.2f | %.2f |" % (sw, so, sw / n, (sw - so) / n))
print("slurm / local wall time: %.3f; Slurm's overhead per job beyond the local backend's: %.2f s (goal under 2 s)"
      % (sw / lw, (sw - so) / n - (lw - lo) / n))
EOF
