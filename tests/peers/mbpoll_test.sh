#!/usr/bin/env bash
# mbpoll, a Modbus master nobody here wrote, against turntable-sim: identification and status,
# a speed write read back, a move started and seen to finish, and exceptions 2 and 3.
# mbpoll needs -1 to poll once and exit; -0 makes references zero-based like REGISTERS.md.
set -u
command -v mbpoll > /dev/null || { echo "FAIL: mbpoll is not installed (tools/install-deps.sh installs it)"; exit 1; }
. "$(dirname "$0")/sim_harness.sh"
start_sim "$1" --time-scale 10
# Usage: mb OPTIONS [-- VALUES TO WRITE]; the host goes between them, as mbpoll wants.
mb() {
  local opts=() vals=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do opts+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  vals=("$@")
  mbpoll -m tcp -p "$SIM_PORT" -a 1 -0 -1 "${opts[@]}" 127.0.0.1 "${vals[@]}" 2>&1
}
value() { sed -n 's/^\[[0-9]*\]:[[:space:]]*//p' | tr '\n' ' ' | sed 's/ $//'; }

ident=$(mb -t 3:hex -r 0 -c 4 | value)
[ "$ident" = "0x5052 0x0002 0x0000 0x0001" ] || fail "identification registers read '$ident'"
state=$(mb -t 3 -r 4 | value)
[ "$state" = "0" ] || fail "state reads '$state', expected 0 (idle)"

# Each mbpoll call is a new process and connection: gaps between polls can outlast the host
# watchdog (3 s virtual = 0.3 s real at 10x), which is not what this test is about. Switch it off.
mb -t 4 -r 10 -- 0 > /dev/null || fail "writing WATCHDOG_MS"
mb -t 4 -r 1 -- 1500 > /dev/null || fail "writing SPEED_MRPM"
speed=$(mb -t 4 -r 1 | value)
[ "$speed" = "1500" ] || fail "SPEED_MRPM reads back '$speed'"

# Relative move of +90 deg: TARGET_CDEG (HR 3-4, high word first) = 9000, then COMMAND 3.
mb -t 4 -r 3 -- 0 9000 > /dev/null || fail "writing TARGET_CDEG"
mb -t 4 -r 0 -- 3 > /dev/null || fail "writing COMMAND"
moving=$(mb -t 3 -r 4 | value)
[ "$moving" = "2" ] || fail "state after the move command reads '$moving', expected 2 (moving)"
for _ in $(seq 100); do
  [ "$(mb -t 3 -r 4 | value)" = "0" ] && break
  sleep 0.1
done
angle=$(mb -t 3 -r 10 | value)
[ "$angle" = "9000" ] || fail "ANGLE_CDEG after the move reads '$angle', expected 9000"

out=$(mb -t 4 -r 200 -c 1); echo "$out" | grep -q "Illegal data address" || fail "HR 200 did not answer exception 2: $out"
out=$(mb -t 4 -r 1 -- 9999); echo "$out" | grep -q "Illegal data value" || fail "speed 9999 did not answer exception 3: $out"
speed=$(mb -t 4 -r 1 | value)
[ "$speed" = "1500" ] || fail "a refused write changed SPEED_MRPM to '$speed'"
echo "mbpoll peer: 1 passed, 0 failed"
