#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""firmware.mcs51_s51_replay: the SDCC image in the s51 simulator answers a recorded request
stream byte for byte as the host build of the firmware does.

    s51_replay.py --s51 S51 --ihx stereowalk_fw.ihx --map stereowalk_fw.map \
        --mem stereowalk_fw.mem --host-replay firmware_mcs51_host_replay \
        --requests requests.hex [--stack-reserve N]

The host side: firmware_mcs51_host_replay (stereowalk_firmware_host) prints its answers, one
line per exchange, and the FPGA's reset image. The 8051 side: s51 (8052, 11.0592 MHz) loads
the image, gets the same reset image at 0x8000 in its external RAM (plain RAM there, as in the
host's board) and, on port 1, no sensor (the pins float high: every SCCB byte is NACKed). This
script plays the host on s51's UART (a FIFO in, a file out): an exchange's bytes, then the
answer up to its 0x00 delimiter, then the next exchange, as the link client waits for each
answer. Exit status 0: equal; 1: different, or s51 failed; 77: s51 is not installed (ctest
reports a skip; scripts/deps.sh installs it, Debian package sdcc-ucsim).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

# The engine's registers (regmap/stereo_regs.toml: addresses 0 .. REG_COUNT - 1), the part of
# the FPGA's bus the firmware reads and writes.
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "regmap",
                       "stereo_regs.toml"), "rb") as _f:
    REG_COUNT = len(tomllib.load(_f)["register"])
BOOT_STEPS = 40000       # instructions before the UART takes input: SDCC's start-up clears
                         # the internal and the external RAM, then hal_mcs51_init and fw_init
RUN_STEPS = 5000000      # at most, for all exchanges (5 s simulated; a breakpoint ends it)
EXCHANGE_TIMEOUT = 5.0   # seconds of wall time for one answer (a few ms simulated)


def parse_stream(path):
    """(line number, bytes, comment) for each exchange of REQUESTS.hex."""
    out = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            data, _, comment = line.partition("#")
            if data.strip():
                out.append((number, bytes(int(w, 16) for w in data.split()), comment.strip()))
    return out


def parse_hex_lines(text):
    return [bytes(int(w, 16) for w in line.split()) for line in text.splitlines()]


def describe(frame):
    """SEQ CMD STATUS LEN of a response frame, or why it is not one."""
    if not frame.endswith(b"\x00") or b"\x00" in frame[:-1]:
        return "not one frame"
    data, out, i = frame[:-1], bytearray(), 0
    while i < len(data):
        code = data[i]
        chunk = data[i + 1:i + code]
        if len(chunk) != code - 1:
            return "bad COBS"
        out += chunk
        i += code
        if code != 0xFF and i < len(data):
            out.append(0)
    if len(out) < 6:
        return "short"
    names = {0: "OK", 1: "BAD_CRC", 2: "BAD_LENGTH", 3: "UNKNOWN_COMMAND", 4: "BAD_ADDRESS",
             5: "READ_ONLY", 6: "OUT_OF_RANGE", 7: "BUSY", 8: "DEVICE"}
    return "seq %d cmd 0x%02x %s len %d" % (out[0], out[1], names.get(out[2], hex(out[2])), out[3])


def code_address(map_path, symbol):
    """A code symbol's address from SDCC's .map ("C:   0000017E  _hal_uart_send ...")."""
    with open(map_path) as f:
        m = re.search(r"^C:\s+([0-9A-Fa-f]+)\s+%s\s" % re.escape(symbol), f.read(), re.M)
    if not m:
        raise RuntimeError("%s not in %s" % (symbol, map_path))
    return int(m.group(1), 16)


def read_answer(out, proc, timeout):
    """The UART's output up to a 0x00 delimiter, or what came before the time ran out or s51
    exited."""
    answer, deadline = b"", time.monotonic() + timeout
    while not answer.endswith(b"\x00") and time.monotonic() < deadline:
        more = out.read()
        if more:
            answer += more
        elif proc.poll() is not None:
            break
        else:
            time.sleep(0.0005)
    return answer


def run_s51(args, exchanges, fpga_image, answer_bytes):
    """Runs the image in s51 on the exchanges; returns its answers and s51's output.

    s51 takes its commands from a file (-C), none from this script: it loads the image and
    the FPGA's reset image, boots (BOOT_STEPS, the UART not looking at its input yet), then
    steps freely with the UART polling its input FIFO at every cycle (uart0_check_often;
    s51's console is not reliable while that is on, hence no interaction). Meanwhile this
    script plays the host: an exchange's bytes into the FIFO, then wait until the answer's
    delimiter is in the output file, then the next. So requests arrive at simulated times
    that depend on the host's load, against the tick interrupt too; no command replayed
    here depends on time. The run ends at a breakpoint: hal_uart_send entered for the last
    byte the host build sent (its count); a few more steps send it, `state` reports the
    stack's high-water mark, and s51 quits."""
    send_at = code_address(args.map, "_hal_uart_send")
    if any(fpga_image[REG_COUNT:]):
        raise RuntimeError("the FPGA image has bytes past its %d registers" % REG_COUNT)
    tmp = tempfile.mkdtemp(prefix="stereowalk-s51-")
    uart_in = os.path.join(tmp, "uart_in")
    uart_out = os.path.join(tmp, "uart_out")
    script = os.path.join(tmp, "replay.cmd")
    os.mkfifo(uart_in)
    open(uart_out, "wb").close()
    with open(script, "w") as f:
        f.write("\n".join([
            'file "%s"' % args.ihx,
            "fill xram 0x8000 0x80ff 0",
            "set memory xram 0x8000 " + " ".join("0x%02x" % b for b in fpga_image[:REG_COUNT]),
            "break 0x%04x %d" % (send_at, answer_bytes),
            "step %d" % BOOT_STEPS,
            "expression uart0_check_often=1",
            "step %d" % RUN_STEPS,
            "expression uart0_check_often=0",
            "step 300",  # the last byte: 80 cycles, and its interrupt
            "state",
            "quit"]) + "\n")
    # Held open for writing (and reading: then neither side's open blocks), so the UART never
    # sees an end of file between exchanges.
    in_fd = os.open(uart_in, os.O_RDWR)
    proc = subprocess.Popen(
        [args.s51, "-t", "8052", "-R", "1", "-b", "-C", script,
         "-S", "in=%s,out=%s" % (uart_in, uart_out)],
        stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    answers, output = [], ""
    try:
        with open(uart_out, "rb") as out:
            for _, request, _ in exchanges:
                os.write(in_fd, request)
                answers.append(read_answer(out, proc, EXCHANGE_TIMEOUT))
                if not answers[-1].endswith(b"\x00"):
                    break  # s51 stopped or the firmware hangs: the rest would time out too
        if len(answers) == len(exchanges) and answers[-1].endswith(b"\x00"):
            output = proc.communicate(timeout=30)[0].decode(errors="replace")
    except subprocess.TimeoutExpired:
        pass
    finally:
        if proc.poll() is None:
            proc.kill()  # ours: started above
            output += proc.communicate()[0].decode(errors="replace")
        os.close(in_fd)
        shutil.rmtree(tmp, ignore_errors=True)
    return answers, output.splitlines()


def stack_start(mem_path):
    """The first stack byte: SDCC's .mem says "Stack starts at: 0xa1 (sp set to 0xa0)"."""
    with open(mem_path) as f:
        m = re.search(r"Stack starts at: (0x[0-9a-fA-F]+)", f.read())
    return int(m.group(1), 16) if m else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--s51", default="s51")
    ap.add_argument("--ihx", required=True)
    ap.add_argument("--map", required=True, help="the image's .map file (symbol addresses)")
    ap.add_argument("--mem", help="the image's .mem file: reports the stack the replay used")
    ap.add_argument("--host-replay", required=True)
    ap.add_argument("--requests", required=True)
    ap.add_argument("--stack-reserve", type=int,
                    help="fail when the replay used more stack bytes than this")
    args = ap.parse_args()

    s51 = shutil.which(args.s51)
    if not s51:
        print("SKIP: s51 (Debian package sdcc-ucsim, installed by scripts/deps.sh) not found")
        return 77
    args.s51 = s51

    exchanges = parse_stream(args.requests)
    fpga_image = parse_hex_lines(subprocess.run(
        [args.host_replay, "--fpga-image"], check=True, capture_output=True, text=True).stdout)[0]
    t0 = time.monotonic()
    expected = parse_hex_lines(subprocess.run(
        [args.host_replay, args.requests], check=True, capture_output=True, text=True).stdout)
    t_host = time.monotonic() - t0
    if len(expected) != len(exchanges):
        print("FAIL: the host replay answered %d exchanges of %d" % (len(expected), len(exchanges)))
        return 1
    bad_stream = [(n, c) for (n, _, c), e in zip(exchanges, expected)
                  if describe(e) in ("not one frame", "bad COBS", "short")]
    if bad_stream:
        for n, c in bad_stream:
            print("FAIL: %s:%d (%s): the host build's answer is not one frame; every line of the "
                  "stream must get exactly one" % (args.requests, n, c))
        return 1

    t0 = time.monotonic()
    try:
        got, output = run_s51(args, exchanges, fpga_image, sum(len(e) for e in expected))
    except (RuntimeError, OSError) as e:
        print("FAIL: s51: %s" % e)
        return 1
    t_s51 = time.monotonic() - t0

    differ = 0
    got += [b""] * (len(exchanges) - len(got))
    for (number, request, comment), want, have in zip(exchanges, expected, got):
        same = want == have
        differ += not same
        print("%s line %2d  %-60s %s" % ("ok  " if same else "DIFF", number, comment[:60],
                                         describe(want)))
        if not same:
            print("       request  %s" % request.hex(" "))
            print("       host     %s" % want.hex(" "))
            print("       s51      %s%s" % (have.hex(" ") or "(nothing)",
                                            "" if have.endswith(b"\x00") else "  (no delimiter)"))

    sim = {}
    for line in output:
        m = re.match(r"Total time since last reset= *([0-9.e+-]+) sec", line)
        if m:
            sim["time"] = float(m.group(1))
        m = re.match(r"Max value of stack pointer= *(0x[0-9a-fA-F]+)", line)
        if m:
            sim["max_sp"] = int(m.group(1), 16)
    summary = "%d exchanges, %d bytes in, %d out; host build %.2f s, s51 %.2f s" % (
        len(exchanges), sum(len(r) for _, r, _ in exchanges), sum(len(e) for e in expected),
        t_host, t_s51)
    if "time" in sim:
        summary += " (%.3f s simulated)" % sim["time"]
    print(summary)

    stack_over = False
    start = stack_start(args.mem) if args.mem else None
    if start is not None and "max_sp" in sim:
        used = sim["max_sp"] - start + 1
        print("stack: SP reached 0x%02X, %d bytes from 0x%02X%s" % (
            sim["max_sp"], used, start,
            "" if args.stack_reserve is None else "; the budget reserves %d" % args.stack_reserve))
        stack_over = args.stack_reserve is not None and used > args.stack_reserve
    elif start is not None:
        print("stack: s51 did not report it")

    if differ:
        print("s51's last output:\n  " + "\n  ".join(output[-15:]))
        print("FAIL: %d of %d answers differ" % (differ, len(exchanges)))
        return 1
    if stack_over:
        print("FAIL: the replay used more stack than the size report reserves")
        return 1
    print("PASS: the SDCC image's answers equal the host build's, byte for byte")
    return 0


if __name__ == "__main__":
    sys.exit(main())
