#!/usr/bin/env python3
"""Writes the generated seeds of tests/fuzz/corpus/ (docs/fuzzing.md): encoded LCM messages, CAN
frame streams, sensor-bus control streams and a candump excerpt in the protocol of
docs/can_protocol.md. The text seeds (vehicle files, missions, configs, scenarios) are copies of
the shipped files. Run from anywhere after a build (the LCM Python types come from BUILD/gen):
    PYTHONPATH=build/gen/python .venv/bin/python tests/fuzz/make_seeds.py
"""
import hashlib
import hmac
import pathlib
import shutil
import struct

import glider_msgs as m

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
CORPUS = HERE / "corpus"
# The key the lcm_command harness signs with (lcm_command_fuzz.cpp key()).
KEY = bytes((0xA5 ^ (i * 7)) & 0xFF for i in range(32))
WALL_US = 1_766_000_000_000_000  # the harness's fixed wall clock


def write(target, name, data):
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data)


def signed(msg):
    msg.mac = bytes(32)
    raw = msg.encode()
    return raw[:-32] + hmac.new(KEY, raw, hashlib.sha256).digest()


def command(code, argument, counter=1, utime=WALL_US):
    c = m.command_t()
    c.utime, c.counter, c.command, c.argument, c.mac = utime, counter, code, argument, bytes(32)
    return c


def lcm_seeds():
    # mode byte 1: signed in place against the fixed wall clock; 0: as received (forged)
    for i, (code, arg) in enumerate([(1, ""), (2, ""), (3, ""), (4, "depth_gain=0.5"),
                                     (5, "/var/lib/gliderd/missions/survey.yaml"), (9, "")]):
        write("lcm_command", f"signed_{i}", b"\x01" + signed(command(code, arg, counter=i + 1)))
    write("lcm_command", "forged_abort", b"\x00" + command(2, "").encode())
    write("lcm_command", "stale_start", b"\x01" + signed(command(1, "", utime=WALL_US - 3_600_000_000)))
    write("lcm_command", "relative_clock", b"\x02" + signed(command(4, "rudder.limit=0.3", utime=12345)))
    # mode byte 3: the other types
    ack = m.command_ack_t()
    ack.utime, ack.counter, ack.command, ack.accepted, ack.reason = WALL_US, 7, 2, True, "ok"
    write("lcm_command", "ack", b"\x03" + ack.encode())
    ti = m.tick_inputs_t()
    ti.tick, ti.utime, ti.imu_new, ti.battery_voltage, ti.command, ti.command_name = 10, 200000, True, 14.8, 4, "x"
    write("lcm_command", "tick_inputs", b"\x03" + ti.encode())
    write("lcm_command", "tick_outputs", b"\x03" + m.tick_outputs_t().encode())
    rc = m.run_config_t()
    rc.vehicle_name, rc.vehicle_yaml, rc.mission_name, rc.mission_yaml = "uppglider", "a: 1\n", "demo", "b: 2\n"
    write("lcm_command", "run_config", b"\x03" + rc.encode())
    write("lcm_command", "imu", b"\x03" + m.imu_t().encode())
    write("lcm_command", "estimate", b"\x03" + m.estimate_t().encode())


def crc8(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def frame(can_id, data7):
    data7 = bytes(data7)
    return can_id, data7 + bytes([crc8(struct.pack("<H", can_id) + data7)])


def node_traffic(seconds=2.0):
    """Status (10 Hz) and heartbeats (5 Hz) of the three actuators and the power node."""
    frames = []
    for k in range(int(seconds * 10)):
        t = k * 0.1
        for node, pos in ((0x10, 1200), (0x11, -3400), (0x12, 87)):
            state = 3
            frames.append((t, frame(0x180 + node, struct.pack("<hhBB", pos + k, 5, 12, 0)
                                    + bytes([(state << 4) | (k & 15)]))))
        frames.append((t, frame(0x193, struct.pack("<HhH", 14800 - k, 1200, 9500) + bytes([k & 15]))))
        if k % 2 == 0:
            for node in (0x10, 0x11, 0x12, 0x13):
                frames.append((t, frame(0x700 + node, bytes([3, 0]) + struct.pack("<I", 1000 * k)
                                        + bytes([(1 << 4) | ((k // 2) & 15)]))))
    return frames


def can_seeds():
    # Records: flags, id (LE), dlc, data[8], dt_ms. flags 0x00: the frame as it is.
    traffic = node_traffic()
    out = b""
    for i, (t, (cid, data)) in enumerate(traffic):
        nxt = traffic[i + 1][0] if i + 1 < len(traffic) else t
        out += bytes([0]) + struct.pack("<HB", cid, 8) + data + bytes([int(round((nxt - t) * 1000))])
    write("can_status", "node_traffic", out)
    # CRC fixed by the harness (flag 1), protocol ids (flag 0x10), a setpoint sent (0x20).
    write("can_status", "protocol_ids", b"".join(bytes([0x31, p, 0, 8]) + bytes(8) + b"\x0a" for p in range(24)))
    # Extended, remote and error frames.
    write("can_status", "other_formats", bytes([0x02, 0x93, 0x01, 8]) + bytes(8) + b"\x01"
          + bytes([0x04, 0x93, 0x01, 2]) + bytes(8) + b"\x01" + bytes([0x08, 0x40, 0x00, 8]) + bytes(8) + b"\x01")


def candump_seeds():
    lines = []
    for t, (cid, data) in node_traffic(1.0):
        lines.append(f"({1766000000 + t:017.6f}) can0 {cid:03X}#{data.hex().upper()}")
    lines += ["(1766000001.000000) can0 12345678#DEADBEEF", "(1766000001.000100) can0 7FF#R",
              "(1766000001.000200) can0 123#R8", "(1766000001.000300) can0 20000004#0000080000000000",
              "(1766000001.000400) vcan1 000#"]
    write("candump", "node_traffic.log", ("\n".join(lines) + "\n").encode())
    write("candump", "one_line.log", b"(1436509052.249713) can0 123#DEADBEEF\n")


def sensor_seeds():
    # Byte 0: the set-up (even: the drivers on the bus; odd: the decoders alone); then control
    # bytes, 0 = the emulator's answer as it is. Long runs of 0 take the drivers through reset,
    # configuration and into reading.
    for setup in (0x00, 0x02, 0x20, 0x40, 0x80 | 0x1A):
        write("sensor_registers", f"clean_{setup:02x}", bytes([setup]) + bytes(600))
    write("sensor_registers", "faults", bytes([0x00]) + (bytes(40) + b"\x06\x07\x0f\x17") * 12)
    burst = struct.pack(">hhhhhhh", 100, -200, 8192, 3, -4, 5, 1000) + bytes([1, 10, 0, 20, 0, 30, 0, 0, 0x10])
    prom = struct.pack("<7H", 0x4000, 34982, 36352, 20328, 22354, 26646, 26146)
    write("sensor_registers", "decoders", b"\x01" + b"\x03" + burst + b"\x00" + prom
          + struct.pack("<II", 4958179, 6815414))


def text_seeds():
    copies = {
        "vehicle_file": ["model/vehicles/uppglider.yaml", "model/vehicles/rogue.yaml"],
        "mission": ["tools/missions/demo.yaml", "tools/missions/survey_100m.yaml",
                    "tools/missions/waypoint_box.yaml", "tools/missions/surface_test.yaml",
                    "tools/missions/paper_section5.yaml", "tests/firmware/data/test_mission.yaml"],
        "runtime_config": ["firmware/config/gliderd.yaml", "firmware/config/hil.yaml"],
        "scenario": ["tools/scenarios/paper_open_loop.yaml"],
    }
    for target, files in copies.items():
        for f in files:
            (CORPUS / target).mkdir(parents=True, exist_ok=True)
            shutil.copyfile(ROOT / f, CORPUS / target / pathlib.Path(f).name)


if __name__ == "__main__":
    lcm_seeds()
    can_seeds()
    candump_seeds()
    sensor_seeds()
    text_seeds()
