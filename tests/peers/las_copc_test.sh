#!/usr/bin/env bash
# copc (npm, an independent LAS reader) reads the LAS that plant-synth writes through phenorig's
# LAS writer, against the PLY of the same points.   las_copc_test.sh PLANT_SYNTH SOURCE_DIR
set -euo pipefail
synth=$1
here=$(cd "$(dirname "$0")" && pwd)
bash "$2/tools/npm-ci.sh" "$here/las_copc" > /dev/null
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$synth" field --rows 1 --plants-per-row 3 --seed 9 --out "$dir" > /dev/null
node "$here/las_copc/las_copc_test.mjs" "$dir/field.las" "$dir/field.ply"
