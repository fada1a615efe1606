#!/usr/bin/env bash
# The whole test suite: installs what it needs, builds (host, firmware ports, the MCU image),
# runs every ctest test (unit, integration, peers), fuzzes the firmware's frame handling for a
# bounded time, and checks that common/REGISTERS.md matches the register table.
set -euo pipefail
cd "$(dirname "$0")/.."
FUZZ_SECONDS=${PHENORIG_FUZZ_SECONDS:-60}

tools/install-deps.sh
tools/build.sh

echo "== ctest: unit, integration, peers"
ctest --test-dir build --output-on-failure -j2 --timeout 300

echo "== MCU image"
test -f build/mcu/turntable-fw.elf || { echo "build/mcu/turntable-fw.elf was not built"; exit 1; }
arm-none-eabi-size build/mcu/turntable-fw.elf

echo "== fuzz: firmware frame handling for ${FUZZ_SECONDS} s"
if [ ! -f build/fuzz/build.ninja ]; then
  CC=clang CXX=clang++ cmake -S . -B build/fuzz -G Ninja -DPHENORIG_FUZZ=ON > build/fuzz-configure.log 2>&1 ||
    { cat build/fuzz-configure.log; exit 1; }
fi
ninja -C build/fuzz
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp tests/fuzz/corpus/modbus_pdu/* "$work"/
build/fuzz/bin/fuzz_modbus_pdu -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 "$work" 2>&1 | tail -n 3

if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  echo "== common/REGISTERS.md is current"
  git diff --exit-code -- common/REGISTERS.md || { echo "REGISTERS.md changed: commit the regenerated file"; exit 1; }
fi
echo "phenorig tests: all stages passed"
