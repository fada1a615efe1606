#!/usr/bin/env bash
# Installs the Debian 12 packages phenorig builds and tests with. Idempotent: it calls apt only
# when a package is missing. Run as root (or with sudo).
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config ccache git
  libmodbus-dev libgpiod-dev libexpected-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev
  libeigen3-dev libpcl-dev libcgal-dev libnanoflann-dev  # the trait engine
  libgdal-dev gdal-bin                          # field plot maps (GeoJSON, Shapefile, GeoPackage) and their CRS; ogr2ogr as a peer
  libboost-math-dev python3-statsmodels             # models: distributions; statsmodels as their peer
  cloudcompare                                  # peer: point roughness (headless, -ROUGH)
  libjemalloc-dev                               # the allocator: large blocks on huge pages
  libembree-dev libopencv-dev                   # rig-sim's renderer; images, silhouettes, calibration
  colmap                                        # photogrammetry: the sparse stage (Debian's CPU build)
  libsqlite3-dev libsqlitecpp-dev               # the rig's database
  libcpp-httplib-dev libsystemd-dev             # phenorigd's HTTP API; sd_notify
  python3-open3d                                # peer: Open3D reads what we write
  r-cran-dbscan                                 # peer: R's hdbscan checks ours
  libaravis-dev aravis-tools-cli                # GigE Vision / USB3 Vision cameras, and arv-tool as a peer
  libcamera-dev                                 # Raspberry Pi class cameras (V4L2 comes with the kernel headers)
  clang libclang-rt-14-dev                      # libFuzzer and the sanitizers
  gcc-arm-none-eabi libnewlib-arm-none-eabi     # the Cortex-M image
  mbpoll python3-pymodbus python3-serial-asyncio  # Modbus peers (Debian's pymodbus 3.0 imports serial_asyncio
                                                # without depending on it)
  socat wrk                                     # the RTU pty pair, the API load test
  slurmctld slurmd slurm-client munge           # the single-node Slurm cluster the job tests run on
  chromium                                      # the dashboard's browser tests (Playwright drives Debian's build)
)
# The dashboard builds with Node.js and npm: Debian's (18) where none is installed yet.
command -v npm > /dev/null || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "phenorig: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" > /dev/null
fi
