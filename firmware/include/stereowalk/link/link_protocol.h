// SPDX-License-Identifier: Apache-2.0
/* The serial parameter link between the main CPU and the stereo board's microcontroller: the
 * one definition of the protocol, included by the firmware (C99, SDCC and gcc) and the host
 * client (C++). docs/serial-link.md explains it; this header is what both sides compile.
 *
 * Framing: each packet is COBS-encoded and ends with one 0x00 byte, so a receiver that lost
 * its place resynchronizes at the next 0x00. An empty frame (0x00 0x00) is ignored.
 *
 * Packet, after COBS decoding (all multi-byte payload fields little-endian):
 *   request : SEQ CMD LEN PAYLOAD[LEN] CRC_HI CRC_LO
 *   response: SEQ CMD|0x80 STATUS LEN PAYLOAD[LEN] CRC_HI CRC_LO
 * CRC: CRC-16/CCITT-FALSE (polynomial 0x1021, initial 0xFFFF, not reflected, no final XOR)
 * over every byte before it, sent most significant byte first (so the CRC of a whole packet,
 * CRC included, is 0). STATUS is LINK_OK for an ACK, else the NACK code; a NACK has LEN 0.
 * SEQ: the host's choice, echoed. A request with the SEQ and CRC of the previous one, within
 * LINK_RETRY_WINDOW_MS of its answer, is a retry: the firmware sends its previous response
 * again and does not execute it twice. Frames that are no request (fewer than 5 bytes, a bad
 * CRC, LEN not the frame's) get a NACK that is not remembered.
 */
#ifndef STEREOWALK_LINK_PROTOCOL_H
#define STEREOWALK_LINK_PROTOCOL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LINK_PROTOCOL_VERSION 1u

/* Sizes, in bytes. */
#define LINK_PAYLOAD_MAX 32u  /* request and response payloads */
#define LINK_REQUEST_HEADER 3u   /* SEQ CMD LEN */
#define LINK_RESPONSE_HEADER 4u  /* SEQ CMD STATUS LEN */
#define LINK_CRC_BYTES 2u
#define LINK_REQUEST_MIN (LINK_REQUEST_HEADER + LINK_CRC_BYTES)
#define LINK_PACKET_MAX (LINK_RESPONSE_HEADER + LINK_PAYLOAD_MAX + LINK_CRC_BYTES)
/* COBS adds one code byte per started run of 254 bytes: one, below 254. */
#define LINK_ENCODED_MAX (LINK_PACKET_MAX + 1u)
#define LINK_FRAME_DELIMITER 0x00u

#define LINK_RESPONSE_FLAG 0x80u /* CMD of a response: the request's CMD | 0x80 */

/* How long the firmware remembers its last answer for a retry (the host retries sooner). */
#define LINK_RETRY_WINDOW_MS 250u

/* Commands (CMD of a request) and their payloads: request -> ACK payload. */
#define LINK_CMD_PING 0x01u         /* any bytes -> the same bytes */
#define LINK_CMD_VERSION 0x02u      /* - -> LINK_PROTOCOL_VERSION, firmware major, minor,
                                       engine ID, engine VERSION, LINK_PAYLOAD_MAX,
                                       engine register count, camera register count */
#define LINK_CMD_REG_READ 0x10u     /* addr -> value */
#define LINK_CMD_REG_WRITE 0x11u    /* addr value -> - */
#define LINK_CMD_BLOCK_READ 0x12u   /* addr count(1..LINK_PAYLOAD_MAX) -> count values */
#define LINK_CMD_BLOCK_WRITE 0x13u  /* addr values(1..LINK_PAYLOAD_MAX-1) -> -; all checked first */
#define LINK_CMD_MAP_WRITE 0x14u    /* offset(u16 LE) bytes(1..LINK_PAYLOAD_MAX-2) -> -: the
                                       bytes into the map RAM buffer that is not active, from
                                       byte `offset` on (MAP_ADDR_LO/HI, then MAP_DATA per
                                       byte); offset + count <= the map's 8 KiB, else
                                       BAD_ADDRESS. Repeating it writes the same bytes again,
                                       so a retry is harmless */
#define LINK_CMD_CAM_READ 0x20u     /* sensor reg -> value */
#define LINK_CMD_CAM_WRITE 0x21u    /* sensor reg value -> - */
#define LINK_CMD_PARAM_COMMIT 0x30u /* (addr value) pairs, shadowed registers only, 1..16 pairs
                                       -> FRAME_COUNT (u16): the set, checked whole (ranges and
                                       DISP_MAX >= DISP_MIN + 2 with the registers it leaves
                                       alone), is written under CTRL.PARAM_HOLD, so the first
                                       frame to start after the ACK uses all of it */
#define LINK_CMD_STATUS 0x40u       /* - -> engine STATUS, FRAME_COUNT (u16), then u16 counters:
                                       packets executed, CRC errors, framing errors, UART
                                       receive overruns, NACKs sent, retries answered again */

/* STATUS of a response. */
#define LINK_OK 0x00u
#define LINK_NACK_BAD_CRC 0x01u          /* the CRC does not match */
#define LINK_NACK_BAD_LENGTH 0x02u       /* a frame of fewer than 5 bytes or LEN not the
                                            frame's (not remembered), or a payload size the
                                            command does not take */
#define LINK_NACK_UNKNOWN_COMMAND 0x03u
#define LINK_NACK_BAD_ADDRESS 0x04u      /* no such register or sensor, or not a parameter */
#define LINK_NACK_READ_ONLY 0x05u
#define LINK_NACK_OUT_OF_RANGE 0x06u     /* a value outside the register map's range */
#define LINK_NACK_BUSY 0x07u             /* the sensor is restarting (2 ms after a SOFT_RESET
                                            write; it needs 1 ms) */
#define LINK_NACK_DEVICE 0x08u           /* the sensor did not acknowledge on its SCCB bus */

/* Byte offsets in a decoded packet. */
#define LINK_OFFSET_SEQ 0u
#define LINK_OFFSET_CMD 1u
#define LINK_OFFSET_REQUEST_LEN 2u
#define LINK_OFFSET_STATUS 2u
#define LINK_OFFSET_RESPONSE_LEN 3u

#define LINK_STATUS_PAYLOAD 15u  /* bytes of a STATUS response */
#define LINK_VERSION_PAYLOAD 8u
#define LINK_COMMIT_PAIRS_MAX 16u

/* The stereo board's wiring: sensor n (0 left, 1 right) answers at this 7-bit SCCB address. */
#define LINK_CAMERA_COUNT 2u
#define LINK_CAMERA_SCCB_ADDRESS(n) (0x30u + (n))

/* CRC-16/CCITT-FALSE: link_crc16_update(0xFFFF, b0), then each next byte. */
uint16_t link_crc16_update(uint16_t crc, uint8_t byte);
uint16_t link_crc16(const uint8_t *data, uint8_t length);

/* COBS. link_cobs_encode writes length + 1 bytes (for length < 254; no delimiter) and returns
 * that count. link_cobs_decode decodes in place and returns the decoded length, or
 * LINK_COBS_ERROR when a code byte points past the end of the frame. */
#define LINK_COBS_ERROR 0xFFu
uint8_t link_cobs_encode(const uint8_t *in, uint8_t length, uint8_t *out);
uint8_t link_cobs_decode(uint8_t *buffer, uint8_t length);

#ifdef __cplusplus
}
#endif

#endif /* STEREOWALK_LINK_PROTOCOL_H */
