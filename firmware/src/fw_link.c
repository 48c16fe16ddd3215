// SPDX-License-Identifier: Apache-2.0
/* Executes link requests (stereowalk/link/link_protocol.h) and sends the responses. Every value
 * is checked against the register maps (stereo_regs.h, camera_regs.h, generated from regmap/)
 * before anything is written; a request either runs whole or is refused with a NACK. */
#include "fw_internal.h"

#include "stereowalk/regmap/camera_regs.h"
#include "stereowalk/regmap/stereo_regs.h"

/* The response being built and, afterwards, the one a retry gets again. */
static FW_XDATA uint8_t response[LINK_PACKET_MAX];
static FW_XDATA uint8_t response_length;
static FW_XDATA uint8_t encoded[LINK_ENCODED_MAX];

/* The last request answered: a retry has the same SEQ and CRC. */
static FW_XDATA uint8_t last_valid;
static FW_XDATA uint8_t last_seq;
static FW_XDATA uint16_t last_crc;
static FW_XDATA uint16_t last_at; /* hal_millis() when it was answered */

/* A retry comes within LINK_RETRY_WINDOW_MS; after that the memory is forgotten (from the main
 * loop, so the 16-bit counter's wrap cannot bring it back), and a new host that happens to
 * start with the same SEQ and request is executed. */
void fw_link_poll(void) {
  if (last_valid && (uint16_t)(hal_millis() - last_at) >= LINK_RETRY_WINDOW_MS) last_valid = 0;
}

void fw_link_init(void) {
  last_valid = 0;
  last_seq = 0;
  last_crc = 0;
  response_length = 0;
}

/* The NACK of a frame that is no request (too short, bad CRC), from its own buffer: the retry
 * memory (response, last_seq, last_crc) keeps the last request's answer. */
static FW_XDATA uint8_t frame_nack[LINK_RESPONSE_HEADER + LINK_CRC_BYTES];

/* Fills in a response's header and CRC (its payload already at LINK_RESPONSE_HEADER); returns
 * its length. A NACK carries no payload. */
static uint8_t seal(FW_XDATA uint8_t *packet, uint8_t seq, uint8_t cmd, uint8_t status,
                    uint8_t payload_length) {
  uint16_t crc;
  uint8_t n;
  if (status != LINK_OK) {
    payload_length = 0;
    ++fw_counters.nacks;
  }
  packet[LINK_OFFSET_SEQ] = seq;
  packet[LINK_OFFSET_CMD] = (uint8_t)(cmd | LINK_RESPONSE_FLAG);
  packet[LINK_OFFSET_STATUS] = status;
  packet[LINK_OFFSET_RESPONSE_LEN] = payload_length;
  n = (uint8_t)(LINK_RESPONSE_HEADER + payload_length);
  crc = link_crc16(packet, n);
  packet[n++] = (uint8_t)(crc >> 8);
  packet[n++] = (uint8_t)crc;
  return n;
}

static void send_packet(FW_XDATA const uint8_t *packet, uint8_t length) {
  const uint8_t n = link_cobs_encode(packet, length, encoded);
  uint8_t i;
  for (i = 0; i < n; ++i) hal_uart_send(encoded[i]);
  hal_uart_send(LINK_FRAME_DELIMITER);
}

static void send_frame_nack(uint8_t seq, uint8_t cmd, uint8_t status) {
  send_packet(frame_nack, seal(frame_nack, seq, cmd, status, 0));
}

/* ---- Register checks ---------------------------------------------------------------------- */

static uint8_t check_write(uint8_t address, uint8_t value) {
  if (!STEREO_REG_IS_MAPPED(address)) return LINK_NACK_BAD_ADDRESS;
  if (!STEREO_REG_IS_WRITABLE(address)) return LINK_NACK_READ_ONLY;
  if (!STEREO_REG_WRITE_OK(address, value)) return LINK_NACK_OUT_OF_RANGE;
  return LINK_OK;
}

static uint8_t u16_lo(uint16_t v) { return (uint8_t)v; }
static uint8_t u16_hi(uint16_t v) { return (uint8_t)(v >> 8); }

static void put_u16(FW_XDATA uint8_t *at, uint16_t v) {
  at[0] = u16_lo(v);
  at[1] = u16_hi(v);
}

/* FRAME_COUNT as one value: reading LO latches HI. */
static uint16_t frame_count(void) {
  const uint8_t lo = hal_fpga_read(STEREO_REG_FRAME_COUNT_LO);
  return (uint16_t)((uint16_t)hal_fpga_read(STEREO_REG_FRAME_COUNT_HI) << 8 | lo);
}

/* ---- Commands: each reads its payload at p (n bytes), writes its answer at out and returns
 * LINK_OK with *out_length set, or a NACK code. ---------------------------------------------- */

static uint8_t cmd_block_read(FW_XDATA const uint8_t *p, uint8_t n, FW_XDATA uint8_t *out,
                              uint8_t *out_length) {
  uint8_t i;
  if (n != 2u || p[1] == 0u || p[1] > LINK_PAYLOAD_MAX) return LINK_NACK_BAD_LENGTH;
  if ((uint16_t)p[0] + p[1] > STEREO_REG_COUNT) return LINK_NACK_BAD_ADDRESS;
  for (i = 0; i < p[1]; ++i) out[i] = hal_fpga_read((uint8_t)(p[0] + i));
  *out_length = p[1];
  return LINK_OK;
}

static uint8_t cmd_block_write(FW_XDATA const uint8_t *p, uint8_t n) {
  uint8_t i, status;
  if (n < 2u) return LINK_NACK_BAD_LENGTH;
  if ((uint16_t)p[0] + (uint8_t)(n - 1u) > STEREO_REG_COUNT) return LINK_NACK_BAD_ADDRESS;
  for (i = 1; i < n; ++i) {
    status = check_write((uint8_t)(p[0] + i - 1u), p[i]);
    if (status != LINK_OK) return status;
  }
  for (i = 1; i < n; ++i) hal_fpga_write((uint8_t)(p[0] + i - 1u), p[i]);
  return LINK_OK;
}

/* The map RAM's size: the range of the map pointer (MAP_ADDR_HI:LO). */
#define MAP_BYTES ((uint16_t)((uint16_t)(STEREO_MAP_ADDR_HI_MAX + 1u) << 8))

static uint8_t cmd_map_write(FW_XDATA const uint8_t *p, uint8_t n) {
  uint16_t offset;
  uint8_t i, count;
  if (n < 3u) return LINK_NACK_BAD_LENGTH;
  offset = (uint16_t)((uint16_t)p[1] << 8 | p[0]);
  count = (uint8_t)(n - 2u);
  if (offset > (uint16_t)(MAP_BYTES - count)) return LINK_NACK_BAD_ADDRESS;
  hal_fpga_write(STEREO_REG_MAP_ADDR_LO, u16_lo(offset));
  hal_fpga_write(STEREO_REG_MAP_ADDR_HI, u16_hi(offset));
  for (i = 2; i < n; ++i) hal_fpga_write(STEREO_REG_MAP_DATA, p[i]);
  return LINK_OK;
}

static uint8_t cmd_param_commit(FW_XDATA const uint8_t *p, uint8_t n, FW_XDATA uint8_t *out,
                                uint8_t *out_length) {
  uint8_t i, status, ctrl, disp_min, disp_max;
  if (n == 0u || (n & 1u) != 0u || n > 2u * LINK_COMMIT_PAIRS_MAX) return LINK_NACK_BAD_LENGTH;
  disp_min = (uint8_t)((hal_fpga_read(STEREO_REG_DISP_MIN) & STEREO_DISP_MIN_MASK) >>
                       STEREO_DISP_MIN_LSB);
  disp_max = (uint8_t)((hal_fpga_read(STEREO_REG_DISP_MAX) & STEREO_DISP_MAX_MASK) >>
                       STEREO_DISP_MAX_LSB);
  for (i = 0; i < n; i = (uint8_t)(i + 2u)) {
    if (!STEREO_REG_IS_SHADOWED(p[i])) {
      return STEREO_REG_IS_MAPPED(p[i]) && !STEREO_REG_IS_WRITABLE(p[i]) ? LINK_NACK_READ_ONLY
                                                                        : LINK_NACK_BAD_ADDRESS;
    }
    status = check_write(p[i], p[i + 1u]);
    if (status != LINK_OK) return status;
    if (p[i] == STEREO_REG_DISP_MIN) disp_min = p[i + 1u];
    if (p[i] == STEREO_REG_DISP_MAX) disp_max = p[i + 1u];
  }
  if ((uint16_t)disp_max < (uint16_t)disp_min + STEREO_DISP_RANGE_MIN_GAP) return LINK_NACK_OUT_OF_RANGE;
  /* No frame start takes a half-written set: hold, write, then CTRL as it was (released,
   * unless the host holds the parameters itself to stage more). */
  ctrl = (uint8_t)(hal_fpga_read(STEREO_REG_CTRL) & (uint8_t)~STEREO_CTRL_SOFT_RESET_MASK);
  hal_fpga_write(STEREO_REG_CTRL, (uint8_t)(ctrl | STEREO_CTRL_PARAM_HOLD_MASK));
  for (i = 0; i < n; i = (uint8_t)(i + 2u)) hal_fpga_write(p[i], p[i + 1u]);
  hal_fpga_write(STEREO_REG_CTRL, ctrl);
  put_u16(out, frame_count());
  *out_length = 2;
  return LINK_OK;
}

static uint8_t cmd_status(uint8_t n, FW_XDATA uint8_t *out, uint8_t *out_length) {
  static FW_XDATA fw_counters_t c; /* static: 12 bytes of locals would not fit in data */
  if (n != 0u) return LINK_NACK_BAD_LENGTH;
  out[0] = hal_fpga_read(STEREO_REG_STATUS);
  put_u16(out + 1, frame_count());
  fw_get_counters(&c);
  put_u16(out + 3, c.packets);
  put_u16(out + 5, c.crc_errors);
  put_u16(out + 7, c.framing_errors);
  put_u16(out + 9, c.overruns);
  put_u16(out + 11, c.nacks);
  put_u16(out + 13, c.retries);
  *out_length = LINK_STATUS_PAYLOAD;
  return LINK_OK;
}

static uint8_t execute(uint8_t cmd, FW_XDATA const uint8_t *p, uint8_t n, FW_XDATA uint8_t *out,
                       uint8_t *out_length) {
  uint8_t i, status;
  *out_length = 0;
  switch (cmd) {
    case LINK_CMD_PING:
      for (i = 0; i < n; ++i) out[i] = p[i];
      *out_length = n;
      return LINK_OK;
    case LINK_CMD_VERSION:
      if (n != 0u) return LINK_NACK_BAD_LENGTH;
      out[0] = LINK_PROTOCOL_VERSION;
      out[1] = FW_VERSION_MAJOR;
      out[2] = FW_VERSION_MINOR;
      out[3] = hal_fpga_read(STEREO_REG_ID);
      out[4] = hal_fpga_read(STEREO_REG_VERSION);
      out[5] = LINK_PAYLOAD_MAX;
      out[6] = STEREO_REG_COUNT;
      out[7] = CAMERA_REG_COUNT;
      *out_length = LINK_VERSION_PAYLOAD;
      return LINK_OK;
    case LINK_CMD_REG_READ:
      if (n != 1u) return LINK_NACK_BAD_LENGTH;
      if (!STEREO_REG_IS_MAPPED(p[0])) return LINK_NACK_BAD_ADDRESS;
      out[0] = hal_fpga_read(p[0]);
      *out_length = 1;
      return LINK_OK;
    case LINK_CMD_REG_WRITE:
      if (n != 2u) return LINK_NACK_BAD_LENGTH;
      status = check_write(p[0], p[1]);
      if (status == LINK_OK) hal_fpga_write(p[0], p[1]);
      return status;
    case LINK_CMD_BLOCK_READ:
      return cmd_block_read(p, n, out, out_length);
    case LINK_CMD_BLOCK_WRITE:
      return cmd_block_write(p, n);
    case LINK_CMD_MAP_WRITE:
      return cmd_map_write(p, n);
    case LINK_CMD_CAM_READ: {
      uint8_t value = 0;
      if (n != 2u) return LINK_NACK_BAD_LENGTH;
      status = fw_camera_read(p[0], p[1], &value);
      if (status == LINK_OK) {
        out[0] = value;
        *out_length = 1;
      }
      return status;
    }
    case LINK_CMD_CAM_WRITE:
      if (n != 3u) return LINK_NACK_BAD_LENGTH;
      return fw_camera_write(p[0], p[1], p[2]);
    case LINK_CMD_PARAM_COMMIT:
      return cmd_param_commit(p, n, out, out_length);
    case LINK_CMD_STATUS:
      return cmd_status(n, out, out_length);
    default:
      return LINK_NACK_UNKNOWN_COMMAND;
  }
}

void fw_link_handle(FW_XDATA uint8_t *packet, uint8_t length) {
  uint8_t n, seq, cmd, status, out_length;
  uint16_t crc;
  n = link_cobs_decode(packet, length);
  if (n == LINK_COBS_ERROR) {
    ++fw_counters.framing_errors; /* the framing is lost: no answer */
    return;
  }
  if (n < LINK_REQUEST_MIN) {
    /* Too short to carry a CRC: answered with what it has, never executed. */
    send_frame_nack(n > 0u ? packet[LINK_OFFSET_SEQ] : 0u, n > 1u ? packet[LINK_OFFSET_CMD] : 0u,
                    LINK_NACK_BAD_LENGTH);
    return;
  }
  seq = packet[LINK_OFFSET_SEQ];
  cmd = packet[LINK_OFFSET_CMD];
  crc = (uint16_t)((uint16_t)packet[n - 2u] << 8 | packet[n - 1u]);
  if (link_crc16(packet, (uint8_t)(n - LINK_CRC_BYTES)) != crc) {
    ++fw_counters.crc_errors;
    send_frame_nack(seq, cmd, LINK_NACK_BAD_CRC);
    return;
  }
  if (packet[LINK_OFFSET_REQUEST_LEN] != (uint8_t)(n - LINK_REQUEST_MIN) ||
      packet[LINK_OFFSET_REQUEST_LEN] > LINK_PAYLOAD_MAX) {
    /* LEN does not match the frame: not the packet the host sent (a delimiter lost to noise
     * can add a zero byte that the CRC does not see). Like BAD_CRC, not a request: not
     * executed, not remembered, so the host's retry of it runs. */
    send_frame_nack(seq, cmd, LINK_NACK_BAD_LENGTH);
    return;
  }
  if (last_valid && seq == last_seq && crc == last_crc) {
    ++fw_counters.retries; /* the host missed our answer: the same answer, nothing done again */
    send_packet(response, response_length);
    return;
  }
  ++fw_counters.packets;
  status = execute(cmd, packet + LINK_REQUEST_HEADER, packet[LINK_OFFSET_REQUEST_LEN],
                   response + LINK_RESPONSE_HEADER, &out_length);
  response_length = seal(response, seq, cmd, status, out_length);
  last_valid = 1;
  last_seq = seq;
  last_crc = crc;
  last_at = hal_millis();
  send_packet(response, response_length);
}
