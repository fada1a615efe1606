#!/usr/bin/env bash
# Configures and builds into build/ (programs land in build/bin/). Extra arguments are targets.
set -euo pipefail
cd "$(dirname "$0")/.."
launcher=()
# ccache keyed on paths relative to the checkout, so a second clone (CI's) reuses the first's objects.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
[ -f build/build.ninja ] || cmake -S . -B build -G Ninja "${launcher[@]}" > build-configure.log 2>&1 ||
  { cat build-configure.log; exit 1; }
rm -f build-configure.log
ninja -C build "$@"
