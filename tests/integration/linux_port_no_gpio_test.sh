#!/usr/bin/env bash
# turntable-linux on a machine without the board's GPIO chip stops with one clear line and exit 1.
set -u
bin=$1
board=$(mktemp --suffix=.toml)
trap 'rm -f "$board"' EXIT
cat > "$board" <<'TOML'
[gpio]
chip = "phenorig-absent-chip"
[modbus]
tcp = "127.0.0.1:0"
TOML
out=$("$bin" --board "$board" 2>&1); rc=$?
[ $rc -eq 1 ] || { echo "FAIL: exit $rc, expected 1: $out"; exit 1; }
expected="turntable-linux: GPIO chip 'phenorig-absent-chip' not found"
case "$out" in "$expected"*) ;; *) echo "FAIL: message was: $out"; exit 1 ;; esac
[ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || { echo "FAIL: more than one line: $out"; exit 1; }
printf '[gpio]\nchip = "x"\n' > "$board"
out=$("$bin" --board "$board" 2>&1); rc=$?
[ $rc -eq 2 ] && [[ "$out" == *"needs exactly one of tcp"* ]] || { echo "FAIL: missing [modbus]: $rc $out"; exit 1; }
printf '[gpio]\nchip = "x"\n[modbus]\ntcp = "127.0.0.1:0"\n[climate]\nsensor = "dht22"\n' > "$board"
out=$("$bin" --board "$board" 2>&1); rc=$?
[ $rc -eq 2 ] && [[ "$out" == *'climate.sensor must be "none", "ds18b20" or "sht3x", not "dht22"'* ]] ||
  { echo "FAIL: unknown climate sensor: $rc $out"; exit 1; }
echo "linux port without GPIO: 1 passed, 0 failed"
