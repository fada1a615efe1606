#!/usr/bin/env bash
# The whole test suite: installs what it needs, builds (host, firmware ports, the MCU image, the
# dashboard), runs every ctest test (unit, integration, peers, the dashboard in Chromium) while every parser is fuzzed for a shared,
# bounded time beside them (at a lower priority), and checks that common/REGISTERS.md matches
# the register table.
set -euo pipefail
cd "$(dirname "$0")/.."
FUZZ_SECONDS=${PHENORIG_FUZZ_SECONDS:-300}

tools/install-deps.sh
tools/build.sh
tools/web.sh

echo "== fuzz targets (clang, ASan + UBSan)"
tools/fuzz.sh build
fuzz_log=$(mktemp)
trap 'rm -f "$fuzz_log"' EXIT
nice -n 10 tools/fuzz.sh "$FUZZ_SECONDS" > "$fuzz_log" 2>&1 &
fuzz_pid=$!

echo "== ctest: unit, integration, peers"
ctest_rc=0
ctest --test-dir build --output-on-failure -j2 --timeout 300 || ctest_rc=$?

echo "== fuzz: every parser, ${FUZZ_SECONDS} s in all"
fuzz_rc=0
wait "$fuzz_pid" || fuzz_rc=$?
cat "$fuzz_log"
[ "$ctest_rc" -eq 0 ] || { echo "ctest failed"; exit 1; }
[ "$fuzz_rc" -eq 0 ] || { echo "fuzzing found a crash"; exit 1; }

echo "== MCU image"
test -f build/mcu/turntable-fw.elf || { echo "build/mcu/turntable-fw.elf was not built"; exit 1; }
arm-none-eabi-size build/mcu/turntable-fw.elf

if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  echo "== common/REGISTERS.md is current"
  git diff --exit-code -- common/REGISTERS.md || { echo "REGISTERS.md changed: commit the regenerated file"; exit 1; }
fi
echo "phenorig tests: all stages passed"
