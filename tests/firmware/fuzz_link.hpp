// SPDX-License-Identifier: Apache-2.0
// The firmware fuzz target's harness (fuzz_link.cpp), for libFuzzer (scripts/fuzz_firmware.sh)
// and for the corpus replay test (fuzz_link_replay.cpp).
//
// An input: one configuration byte, then the bytes the UART receives.
//   bits 0-1  the main loop polls after every 1, 5, 31 or 97 received bytes (97 overruns the
//             64-byte receive ring)
//   bits 2-3  milliseconds that pass per poll: 0, 1, 2 or 7 (the sensors' restart)
//   bit 4     sensor 1 does not answer on SCCB
//   bit 5     every 61st byte arrives with a UART framing error
//   bit 6     hal_idle() lets 1 ms pass
//   bit 7     the engine completes a frame at every poll (FRAME_COUNT, frame starts)
// Oracle (abort() on a violation): every response is well formed (COBS, CRC, LEN <= 32, a NACK
// without payload); the responses answer, in order, frames of the input (all of them when no
// byte was lost or errored), each as the protocol says (NACK BAD_LENGTH for a packet too short
// for a CRC, NACK BAD_CRC, an ACK only for a packet with a correct CRC, or a retry's repeated
// answer); the registers change only when the input holds a write request with a correct CRC.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stereowalk::fwtest {

struct FuzzOutcome {
  int frames = 0;     // non-empty frames in the input
  int valid = 0;      // of them, packets with a correct CRC
  int responses = 0;
  int acks = 0;
  bool registers_changed = false;
};

FuzzOutcome run_fuzz_input(const std::uint8_t* data, std::size_t size);

}  // namespace stereowalk::fwtest
