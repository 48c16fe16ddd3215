#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes requests.hex, the recorded request stream of the firmware.mcs51_s51_replay test.

    python3 tests/firmware_mcs51/gen_requests.py > tests/firmware_mcs51/requests.hex

One exchange a line: the bytes the host sends (one or more COBS frames, each ending with
0x00), hex, then '#' and what it is. Every line gets exactly one response frame: the replay
sends a line, waits for the answer, then sends the next, as the host's link client does.
The CRC and COBS here are written from link_protocol.h's description, independently of
firmware/src, so the stream also checks those.
"""
import os
import re
import sys
import tomllib

# The command codes from link_protocol.h and the register addresses from regmap/ (their single
# sources); the CRC and COBS below are written independently on purpose.
_ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
with open(os.path.join(_ROOT, "firmware/include/stereowalk/link/link_protocol.h")) as _h:
    _CMD = {m[1]: int(m[2], 16) for m in re.finditer(r"#define LINK_CMD_(\w+) 0x([0-9A-Fa-f]+)u",
                                                      _h.read())}
PING, VERSION, REG_READ, REG_WRITE = _CMD["PING"], _CMD["VERSION"], _CMD["REG_READ"], _CMD["REG_WRITE"]
BLOCK_READ, BLOCK_WRITE = _CMD["BLOCK_READ"], _CMD["BLOCK_WRITE"]
CAM_READ, CAM_WRITE, PARAM_COMMIT, STATUS = (_CMD["CAM_READ"], _CMD["CAM_WRITE"],
                                             _CMD["PARAM_COMMIT"], _CMD["STATUS"])
MAP_WRITE = _CMD["MAP_WRITE"]


def _addresses(toml):
    with open(os.path.join(_ROOT, "regmap", toml), "rb") as f:
        return {r["name"]: r["address"] for r in tomllib.load(f)["register"]}


_ENGINE, _CAMERA = _addresses("stereo_regs.toml"), _addresses("camera_regs.toml")
ID, CTRL, DISP_MIN, DISP_MAX = _ENGINE["ID"], _ENGINE["CTRL"], _ENGINE["DISP_MIN"], _ENGINE["DISP_MAX"]
DISP_OFFSET, UNIQUENESS = _ENGINE["DISP_OFFSET"], _ENGINE["UNIQUENESS"]
OUTPUT_MODE, SCRATCH = _ENGINE["OUTPUT_MODE"], _ENGINE["SCRATCH"]
REG_COUNT = len(_ENGINE)  # the addresses run 0 .. REG_COUNT - 1
CAM_CHIP_ID, CAM_CTRL, CAM_GAIN, CAM_MEAN_LUMA = (_CAMERA["CHIP_ID"], _CAMERA["CTRL"],
                                                  _CAMERA["GAIN"], _CAMERA["MEAN_LUMA"])


def crc16(data):
    """CRC-16/CCITT-FALSE, bit by bit."""
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else crc << 1
            crc &= 0xFFFF
    return crc


def cobs(data):
    out, run = bytearray(), bytearray()
    for b in data:
        if b == 0:
            out += bytes([len(run) + 1]) + run
            run = bytearray()
        else:
            run.append(b)
            if len(run) == 254:
                out += bytes([255]) + run
                run = bytearray()
    out += bytes([len(run) + 1]) + run
    return bytes(out)


def packet(seq, cmd, payload=b"", length=None, crc_xor=0):
    body = bytes([seq, cmd, len(payload) if length is None else length]) + bytes(payload)
    crc = crc16(body) ^ crc_xor
    return body + bytes([crc >> 8, crc & 0xFF])


def frame(raw):
    return cobs(raw) + b"\x00"


def req(seq, cmd, payload=b"", **kw):
    return frame(packet(seq, cmd, payload, **kw))


def exchanges():
    s = 0

    def seq():
        nonlocal s
        s += 1
        return s

    yield req(seq(), PING, b"stereowalk"), "ping"
    yield req(seq(), PING, bytes([0, 1, 0, 0, 0xFF] + list(range(2, 29)))), \
        "ping, 32 bytes with zeros (COBS runs)"
    yield req(seq(), VERSION), "version"
    yield req(seq(), REG_READ, [ID]), "reg read ID (the simulator's bus is plain RAM)"
    yield req(seq(), REG_WRITE, [SCRATCH, 0xA5]), "reg write SCRATCH"
    yield req(seq(), REG_READ, [SCRATCH]), "reg read SCRATCH"
    yield req(seq(), BLOCK_WRITE, [DISP_OFFSET, 5, 100, 20, 30]), \
        "block write DISP_OFFSET..RELIABILITY_MIN"
    yield req(seq(), BLOCK_READ, [0, REG_COUNT]), "block read of all %d registers" % REG_COUNT
    yield req(seq(), PARAM_COMMIT, [DISP_MIN, 4, DISP_MAX, 40, OUTPUT_MODE, 1]), \
        "param commit DISP_MIN, DISP_MAX, OUTPUT_MODE"
    yield req(seq(), BLOCK_READ, [CTRL, 9]), "block read CTRL..OUTPUT_MODE (PARAM_HOLD released)"
    yield req(seq(), STATUS), "status"
    yield req(seq(), PING, b"crc", crc_xor=0x0001), "bad CRC"
    yield req(seq(), 0x55, b"?"), "unknown command"
    yield req(seq(), REG_WRITE, [ID, 0x12]), "reg write ID: read-only"
    yield req(seq(), REG_WRITE, [DISP_MIN, 62]), "reg write DISP_MIN 62: out of range"
    yield req(seq(), REG_WRITE, [OUTPUT_MODE, 3]), "reg write OUTPUT_MODE 3: out of range"
    yield req(seq(), REG_WRITE, [REG_COUNT, 0]), "reg write 0x%02x: no such register" % REG_COUNT
    yield req(seq(), MAP_WRITE, [0x08, 0x01] + list(range(0x40, 0x50))), \
        "map write 16 bytes at 0x0108 (MAP_ADDR_LO, _HI, then MAP_DATA per byte)"
    yield req(seq(), MAP_WRITE, [0xFF, 0x1F, 1, 2]), "map write past the map's 8 KiB: bad address"
    yield req(seq(), BLOCK_WRITE, [UNIQUENESS, 1, 2, 3, 0x40]), \
        "block write ending in OUTPUT_MODE 0x40: out of range, nothing written"
    yield req(seq(), BLOCK_READ, [REG_COUNT - 6, 8]), "block read past the last register"
    yield req(seq(), BLOCK_READ, [0, 0]), "block read of 0 registers: bad length"
    yield req(seq(), PARAM_COMMIT, [DISP_MIN, 30, DISP_MAX, 31]), \
        "param commit DISP_MAX < DISP_MIN + 2: out of range"
    yield req(seq(), PARAM_COMMIT, [SCRATCH, 1]), "param commit SCRATCH: not a parameter"
    yield req(seq(), PARAM_COMMIT, [ID, 1]), "param commit ID: read-only"
    yield req(seq(), REG_READ, [ID], length=2), "LEN says 2, one byte follows: bad length"
    yield frame(bytes([seq(), PING])), "two bytes, too short for a CRC: bad length"
    yield req(seq(), CAM_READ, [0, CAM_CHIP_ID]), "camera 0 read CHIP_ID: no sensor, NACK"
    yield req(seq(), CAM_WRITE, [1, CAM_GAIN, 32]), "camera 1 write GAIN: no sensor, NACK"
    yield req(seq(), CAM_WRITE, [0, CAM_GAIN, 200]), \
        "camera 0 write GAIN 200: out of range (checked before the bus)"
    yield req(seq(), CAM_WRITE, [0, CAM_MEAN_LUMA, 1]), "camera 0 write MEAN_LUMA: read-only"
    yield req(seq(), CAM_READ, [2, CAM_CHIP_ID]), "camera 2: no such sensor"
    yield req(seq(), CAM_READ, [0, 0x09]), "camera 0 register 0x09: no such register"
    retry = req(seq(), REG_WRITE, [SCRATCH, 0x5A])
    yield retry, "reg write SCRATCH 0x5A"
    yield retry, "the same SEQ and CRC again: a retry, answered again"
    yield req(s, REG_READ, [SCRATCH]), "same SEQ, another CRC: executed"
    yield b"\x00" + req(seq(), PING, b"after an empty frame"), \
        "an empty frame (ignored), then a ping"
    yield bytes([0x05, 0x11, 0x22, 0x00]) + req(seq(), PING, b"x"), \
        "a COBS error (no answer), then a ping"
    yield bytes([0x01] * 40 + [0x00]) + req(seq(), PING, b"y"), \
        "an oversized frame (dropped, no answer), then a ping"
    yield req(seq(), STATUS), "status: the counters"


def main():
    out = sys.stdout
    out.write("# The firmware.mcs51_s51_replay request stream; "
              "tests/firmware_mcs51/gen_requests.py wrote it.\n"
              "# A line: the bytes the host sends (COBS frames ending 00); "
              "each line gets one response.\n")
    for data, what in exchanges():
        out.write(" ".join(f"{b:02x}" for b in data) + "  # " + what + "\n")


if __name__ == "__main__":
    main()
