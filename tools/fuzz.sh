#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) into build/fuzz and runs each over its seed
# corpus for its share of a total budget in seconds (default 60): the firmware's Modbus handling
# a third, the host's parsers (PLY, PCD, text clouds, rig files, the plant CSV, traits tables)
# the rest.
# A crash stops with the target's report; its input is kept as build/fuzz/crash-* to become a
# regression file under tests/fuzz/regressions/<target>/. Longer runs by hand:
#   tools/fuzz.sh 21600        # two hours for the firmware, 40 min for each host parser
#   tools/fuzz.sh build        # build only
set -euo pipefail
cd "$(dirname "$0")/.."
budget=${1:-60}
if [ ! -f build/fuzz/build.ninja ]; then
  launcher=()
  command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  CC=clang CXX=clang++ cmake -S . -B build/fuzz -G Ninja -DPHENORIG_FUZZ=ON "${launcher[@]}" > build/fuzz-configure.log 2>&1 ||
    { cat build/fuzz-configure.log; exit 1; }
fi
ninja -C build/fuzz > build/fuzz-build.log 2>&1 || { tail -n 40 build/fuzz-build.log; exit 1; }
[ "$budget" = build ] && exit 0  # "tools/fuzz.sh build": build only
targets=(modbus_pdu cloud_ply cloud_pcd cloud_xyz cloud_las rig_file plants_csv traits_table)
share_modbus=$((budget / 3)) share_host=$(((budget - budget / 3) / 7))
for target in "${targets[@]}"; do
  seconds=$share_host
  [ "$target" = modbus_pdu ] && seconds=$share_modbus
  [ "$seconds" -ge 1 ] || seconds=1
  work=$(mktemp -d)
  cp tests/fuzz/corpus/"$target"/* "$work"/
  # Inputs that once crashed stay in the corpus, so the fuzzer starts from them too.
  cp tests/fuzz/regressions/"$target"/* "$work"/ 2> /dev/null || true
  out=$(build/fuzz/bin/fuzz_"$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
          -max_len=65536 -artifact_prefix=build/fuzz/ "$work" 2>&1) || {
    echo "$out" | tail -n 40
    echo "fuzz_$target: failed; the input is in build/fuzz/ (crash-*, timeout-*, oom-*)"
    rm -rf "$work"
    exit 1
  }
  runs=$(echo "$out" | grep -o 'Done [0-9]* runs' | grep -o '[0-9]*' || echo "?")
  echo "fuzz_$target: $runs runs in $seconds s, no crash"
  rm -rf "$work"
done
