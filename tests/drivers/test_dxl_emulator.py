"""dynamixel-sdk (the real client library) against the Protocol 2.0 emulator on a pty."""
import time

import pytest
from dynamixel_sdk import COMM_SUCCESS, GroupSyncRead, GroupSyncWrite, PacketHandler, PortHandler

from leap_hand_driver import control_table as ct
from leap_hand_driver import protocol as p
from leap_hand_driver.emulator import DynamixelBus, PtyEmulator


class LoadTolerantPortHandler(PortHandler):
    """The SDK's port with half a second more for every status packet. The SDK waits ~34 ms at 4 Mbps
    (2 x 16 ms USB latency timer + 2 ms); the emulator thread shares this process and a host that may be busy
    (CI's two cores, other jobs), so a late reply would read as a timeout. These tests check the protocol, not
    the latency; the real driver retries such replies instead (backend.TXRX_ATTEMPTS)."""

    def setPacketTimeout(self, packet_length):
        super().setPacketTimeout(packet_length)
        self.packet_timeout += 500.0  # ms


@pytest.fixture
def bus_port():
    bus = DynamixelBus(range(16))
    with PtyEmulator(bus) as emu:
        port = LoadTolerantPortHandler(emu.device)
        assert port.openPort() and port.setBaudRate(4_000_000)
        yield bus, port, PacketHandler(2.0)
        port.closePort()


def test_crc_matches_robotis_reference():
    pkt = bytes([0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00])
    ref = PacketHandler(2.0).updateCRC(0, list(pkt), len(pkt))
    assert p.crc16(pkt) == ref == 0x151D  # e-Manual READ example ends "1D 15" (CRC_L, CRC_H)


def test_stuffing_round_trip():
    body = bytes([0x03, 0xFF, 0xFF, 0xFD, 0x10])
    assert p.stuff(body) == bytes([0x03, 0xFF, 0xFF, 0xFD, 0xFD, 0x10])
    assert p.unstuff(p.stuff(body)) == body


def test_ping_read_write(bus_port):
    bus, port, ph = bus_port
    model, comm, err = ph.ping(port, 7)
    assert (model, comm, err) == (ct.XC330_M288_MODEL_NUMBER, COMM_SUCCESS, 0)
    assert ph.write1ByteTxRx(port, 7, ct.TORQUE_ENABLE.addr, 1) == (COMM_SUCCESS, 0)
    assert ph.read1ByteTxRx(port, 7, ct.TORQUE_ENABLE.addr)[0] == 1
    assert ph.write4ByteTxRx(port, 7, ct.GOAL_POSITION.addr, 2500) == (COMM_SUCCESS, 0)
    time.sleep(0.3)
    pos, comm, _ = ph.read4ByteTxRx(port, 7, ct.PRESENT_POSITION.addr)
    assert comm == COMM_SUCCESS and abs(pos - 2500) < 20


def test_errors_access_limit_and_missing(bus_port):
    bus, port, ph = bus_port
    ph.write1ByteTxRx(port, 2, ct.TORQUE_ENABLE.addr, 1)
    assert ph.write1ByteTxRx(port, 2, ct.OPERATING_MODE.addr, 5)[1] == p.ERR_ACCESS  # EEPROM with torque on
    assert ph.write4ByteTxRx(port, 2, ct.PRESENT_POSITION.addr, 1)[1] == p.ERR_ACCESS  # read-only
    assert ph.write4ByteTxRx(port, 2, ct.GOAL_POSITION.addr, 5000)[1] == p.ERR_DATA_LIMIT
    bus.motors[4].missing = True
    assert ph.ping(port, 4)[1] != COMM_SUCCESS


def test_overheat_sets_alert_and_drops_torque(bus_port):
    bus, port, ph = bus_port
    ph.write1ByteTxRx(port, 5, ct.TORQUE_ENABLE.addr, 1)
    bus.motors[5].temperature_c = 80
    value, comm, err = ph.read1ByteTxRx(port, 5, ct.HARDWARE_ERROR.addr)
    assert comm == COMM_SUCCESS and value & ct.HW_ERR_OVERHEATING and err & p.ERR_ALERT
    assert ph.read1ByteTxRx(port, 5, ct.TORQUE_ENABLE.addr)[0] == 0


def test_sync_write_then_sync_read_16_motors(bus_port):
    bus, port, ph = bus_port
    w = GroupSyncWrite(port, ph, ct.TORQUE_ENABLE.addr, 1)
    for i in range(16):
        w.addParam(i, [1])
    assert w.txPacket() == COMM_SUCCESS
    w = GroupSyncWrite(port, ph, ct.GOAL_POSITION.addr, 4)
    for i in range(16):
        w.addParam(i, list(ct.encode(ct.GOAL_POSITION, 2048 + 20 * i)))
    assert w.txPacket() == COMM_SUCCESS
    r = GroupSyncRead(port, ph, ct.PRESENT_POSITION.addr, 4)
    for i in range(16):
        r.addParam(i)
    time.sleep(0.3)
    for _ in range(30):  # repeated cycles, as the driver's bus loop runs them (its rate is not a test matter)
        assert r.txRxPacket() == COMM_SUCCESS
    assert all(abs(r.getData(i, ct.PRESENT_POSITION.addr, 4) - (2048 + 20 * i)) < 10 for i in range(16))
