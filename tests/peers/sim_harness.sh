# Sourced by the peer tests: starts turntable-sim on a free loopback port and sets SIM_PORT;
# the sim is stopped when the sourcing script exits.
start_sim() {
  local sim_bin=$1; shift
  SIM_OUT=$(mktemp)
  "$sim_bin" --modbus-tcp 127.0.0.1:0 "$@" > "$SIM_OUT" &
  SIM_PID=$!
  trap 'kill $SIM_PID 2>/dev/null; rm -f "$SIM_OUT"' EXIT
  for _ in $(seq 100); do
    SIM_PORT=$(sed -n 's/.*127\.0\.0\.1:\([0-9]*\).*/\1/p' "$SIM_OUT")
    [ -n "$SIM_PORT" ] && return 0
    sleep 0.05
  done
  echo "turntable-sim did not start" >&2
  exit 1
}
fail() { echo "FAIL: $*" >&2; exit 1; }
