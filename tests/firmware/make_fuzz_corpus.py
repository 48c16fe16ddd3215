#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes the fuzz target's seed corpus (tests/firmware/fuzz_corpus/): valid requests of every
command, NACKed ones, corrupt frames, bursts that overrun the receive ring. Each file is one
configuration byte (see fuzz_link.hpp) and then the bytes the UART receives. The replay test
(firmware.fuzz_corpus_replay) checks that valid_* files get an ACK for every frame and nack_*
files only NACKs, so this script's CRC and COBS must agree with the firmware's.

    python3 tests/firmware/make_fuzz_corpus.py [DIR]
"""
import pathlib
import sys
import tomllib

PING, VERSION, REG_READ, REG_WRITE, BLOCK_READ, BLOCK_WRITE = 0x01, 0x02, 0x10, 0x11, 0x12, 0x13
CAM_READ, CAM_WRITE, PARAM_COMMIT, STATUS = 0x20, 0x21, 0x30, 0x40
CTRL, DISP_MIN, DISP_MAX, DISP_OFFSET, UNIQUENESS, OUTPUT_MODE, SCRATCH, ID = 2, 4, 5, 6, 7, 10, 15, 0
CAM_CTRL, CAM_GAIN, CAM_EXPOSURE = 2, 3, 4
MAP_WRITE = 0x14
# The first address past the engine's registers (regmap/stereo_regs.toml, the single source).
with open(pathlib.Path(__file__).parent.parent.parent / "regmap" / "stereo_regs.toml", "rb") as _f:
    REG_COUNT = len(tomllib.load(_f)["register"])


def crc16(data: bytes) -> int:
    """CRC-16/CCITT-FALSE."""
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def cobs(data: bytes) -> bytes:
    out, code_at, code = bytearray([0]), 0, 1
    for b in data:
        if b == 0:
            out[code_at] = code
            code_at, code = len(out), 1
            out.append(0)
            continue
        out.append(b)
        code += 1
        if code == 0xFF:
            out[code_at] = code
            code_at, code = len(out), 1
            out.append(0)
    out[code_at] = code
    return bytes(out)


def packet(seq: int, cmd: int, payload=b"", length=None) -> bytes:
    body = bytes([seq, cmd, len(payload) if length is None else length]) + bytes(payload)
    crc = crc16(body)
    return body + bytes([crc >> 8, crc & 0xFF])


def frame(seq: int, cmd: int, payload=b"", length=None) -> bytes:
    return cobs(packet(seq, cmd, payload, length)) + b"\x00"


def corpus() -> dict:
    c = {}
    c["valid_ping"] = bytes([0]) + frame(1, PING, b"hello")
    c["valid_ping_zeros"] = bytes([0]) + frame(0, PING, bytes(32))
    c["valid_version"] = bytes([0]) + frame(2, VERSION)
    c["valid_reg_read"] = bytes([0]) + frame(3, REG_READ, [ID]) + frame(4, REG_READ, [0x0B])
    c["valid_reg_write"] = bytes([0]) + frame(5, REG_WRITE, [SCRATCH, 0xA5]) + frame(6, REG_WRITE, [CTRL, 0])
    c["valid_block_read"] = bytes([1]) + frame(7, BLOCK_READ, [0, REG_COUNT])
    c["valid_block_write"] = bytes([0]) + frame(8, BLOCK_WRITE, [DISP_MIN, 3, 40, 0, 200, 9, 9, 1])
    c["valid_cam_read"] = bytes([0]) + frame(9, CAM_READ, [0, 0]) + frame(10, CAM_READ, [1, CAM_GAIN])
    c["valid_map_write"] = bytes([0]) + frame(12, MAP_WRITE, [0x00, 0x01] + list(range(1, 31)))
    c["nack_map_write_past_the_map"] = bytes([0]) + frame(13, MAP_WRITE, [0xF8, 0x1F] + [7] * 9)
    c["valid_cam_write"] = bytes([0]) + frame(11, CAM_WRITE, [1, CAM_EXPOSURE, 0x40])
    c["valid_param_commit"] = bytes([0x80]) + frame(
        12, PARAM_COMMIT, [DISP_MIN, 8, DISP_MAX, 48, DISP_OFFSET, 0, OUTPUT_MODE, 2])
    c["valid_status"] = bytes([0x80]) + frame(13, STATUS)
    c["valid_retry"] = bytes([0]) + frame(14, REG_WRITE, [SCRATCH, 1]) * 2
    c["valid_every_command"] = bytes([0x06]) + b"".join([
        frame(20, PING, b"\x00\xff"), frame(21, VERSION), frame(22, REG_READ, [SCRATCH]),
        frame(23, REG_WRITE, [SCRATCH, 0x5A]), frame(24, BLOCK_READ, [4, 7]),
        frame(25, BLOCK_WRITE, [SCRATCH, 7]), frame(26, CAM_READ, [0, CAM_CTRL]),
        frame(27, CAM_WRITE, [0, CAM_GAIN, 32]), frame(28, PARAM_COMMIT, [UNIQUENESS, 90]),
        frame(29, STATUS)])
    # Timing: a sensor's soft reset, then reads while it restarts (1 ms per poll).
    c["timing_cam_reset"] = bytes([0x04]) + frame(30, CAM_WRITE, [0, CAM_CTRL, 0x83]) + b"".join(
        frame(31 + i, CAM_READ, [0, CAM_CTRL]) for i in range(3))
    c["timing_sensor_absent"] = bytes([0x10]) + frame(35, CAM_WRITE, [1, CAM_GAIN, 20])
    # NACKs: each frame a packet with a correct CRC that is refused.
    c["nack_read_only"] = bytes([0]) + frame(40, REG_WRITE, [ID, 1]) + frame(41, CAM_WRITE, [0, 0, 1])
    c["nack_out_of_range"] = bytes([0]) + frame(42, REG_WRITE, [DISP_MAX, 1]) + frame(
        43, PARAM_COMMIT, [DISP_MIN, 30, DISP_MAX, 31]) + frame(44, CAM_WRITE, [0, CAM_GAIN, 200])
    c["nack_bad_length"] = bytes([0]) + frame(45, REG_WRITE, [SCRATCH, 1], length=3) + frame(
        46, PING, bytes(33))
    c["nack_bad_address"] = bytes([0]) + frame(47, REG_READ, [REG_COUNT]) + frame(48, CAM_READ, [2, 0])
    c["nack_commit_not_a_parameter"] = bytes([0]) + frame(52, PARAM_COMMIT, [SCRATCH, 1]) + frame(
        53, PARAM_COMMIT, [UNIQUENESS, 1, ID, 0x53])
    c["nack_unknown_command"] = bytes([0]) + frame(49, 0x55, [1, 2, 3])
    c["nack_bad_crc"] = bytes([0]) + cobs(packet(50, REG_WRITE, [SCRATCH, 2])[:-1] + b"\x00") + b"\x00"
    c["nack_short"] = bytes([0]) + cobs(bytes([51, REG_WRITE])) + b"\x00"
    # Lost framing: not COBS, oversized, unfinished; then a valid request.
    tail = frame(60, REG_WRITE, [SCRATCH, 0x3C])
    c["corrupt_cobs"] = bytes([0]) + bytes([0x09, 0x11, 0x22, 0x00]) + tail
    c["corrupt_oversized"] = bytes([0]) + cobs(packet(61, PING, bytes(range(1, 60)))) + b"\x00" + tail
    c["corrupt_unfinished"] = bytes([0]) + frame(62, REG_WRITE, [SCRATCH, 9])[:5] + tail
    c["corrupt_delimiters"] = bytes([0]) + b"\x00\x00" + tail + b"\x00"
    # Bursts: polled every 97 bytes, so the 64-byte ring overruns; UART framing errors.
    c["burst_overrun"] = bytes([0x03]) + b"".join(frame(70 + i, PING, bytes([i] * 20)) for i in range(6))
    c["burst_uart_errors"] = bytes([0x21]) + b"".join(
        frame(80 + i, REG_WRITE, [SCRATCH, i]) for i in range(12))
    return c


def main() -> None:
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent / "fuzz_corpus")
    out.mkdir(parents=True, exist_ok=True)
    for name, data in corpus().items():
        (out / name).write_bytes(data)


if __name__ == "__main__":
    assert crc16(b"123456789") == 0x29B1
    main()
