#!/usr/bin/python3
"""pymodbus (Debian's python3-pymodbus 3.0) against turntable-sim: identification, the climate
registers, a speed written and read back, a rotation started and seen to finish, FC 23, and exceptions 2 and 3."""
import re
import subprocess
import sys
import time

# The install script installs pymodbus with what it imports (Debian's 3.0 needs serial_asyncio,
# which it does not depend on): an import error is a broken install, and fails.
try:
    from pymodbus.client import ModbusTcpClient
except ImportError as e:
    print("FAIL: pymodbus cannot be imported by /usr/bin/python3 (tools/install-deps.sh installs "
          "python3-pymodbus and python3-serial-asyncio):", e)
    sys.exit(1)

sim = subprocess.Popen([sys.argv[1], "--modbus-tcp", "127.0.0.1:0", "--time-scale", "10"],
                       stdout=subprocess.PIPE, text=True)
try:
    port = int(re.search(r"127\.0\.0\.1:(\d+)", sim.stdout.readline()).group(1))
    c = ModbusTcpClient("127.0.0.1", port=port)
    assert c.connect(), "connect"

    ident = c.read_input_registers(0, 4, slave=1)
    assert not ident.isError(), ident
    assert ident.registers == [0x5052, 2, 0, 1], ident.registers

    # The air beside the plants (map version 2): the sim's sensor reads its dawn minimum, 15 C
    # (mean 20, amplitude 5), within 0.2 C for the first 1000 virtual seconds; humidity 75 %.
    climate = c.read_input_registers(24, 4, slave=1).registers
    assert climate[0] == 0 and climate[2] == 0, climate
    assert 1499 <= climate[1] <= 1520, climate
    assert 7480 <= climate[3] <= 7501, climate

    assert not c.write_register(1, 2500, slave=1).isError()
    assert c.read_holding_registers(1, 1, slave=1).registers == [2500]

    # FC 23: write TURNS = 1 and read SPEED..ACCEL in one request.
    rw = c.readwrite_registers(read_address=1, read_count=2, write_address=5, write_registers=[1], slave=1)
    assert not rw.isError(), rw
    assert rw.registers == [2500, 2400], rw.registers

    # Rotate one turn with 8 pulses (COMMAND 4), wait for idle, read the pulse count.
    assert not c.write_register(7, 8, slave=1).isError()
    assert not c.write_register(0, 4, slave=1).isError()
    assert c.read_input_registers(4, 1, slave=1).registers == [2], "moving"
    deadline = time.time() + 20
    while c.read_input_registers(4, 1, slave=1).registers != [0]:
        assert time.time() < deadline, "the rotation did not finish"
        time.sleep(0.05)
    count = c.read_input_registers(14, 2, slave=1).registers
    assert count == [0, 8], count
    bits = c.read_discrete_inputs(0, 7, slave=1)
    assert bits.bits[1] is False, "not moving any more"

    bad_address = c.read_holding_registers(200, 1, slave=1)
    assert bad_address.isError() and bad_address.exception_code == 2, bad_address
    bad_value = c.write_register(1, 9999, slave=1)
    assert bad_value.isError() and bad_value.exception_code == 3, bad_value
    busy = None
    assert not c.write_register(0, 4, slave=1).isError()
    busy = c.write_register(0, 4, slave=1)  # rotate while rotating
    assert busy.isError() and busy.exception_code == 6, busy
    assert c.read_input_registers(22, 1, slave=1).registers == [1], "LAST_REFUSAL says: moving"
    c.close()
    print("pymodbus peer: 1 passed, 0 failed")
finally:
    sim.terminate()
    sim.wait()
