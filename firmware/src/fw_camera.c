// SPDX-License-Identifier: Apache-2.0
/* The camera sensors on the SCCB bus (regmap/camera_regs.toml): range checks before every
 * write, and the 1 ms a sensor needs after CTRL.SOFT_RESET, during which requests for it get
 * LINK_NACK_BUSY instead of going out on a bus it would not answer. */
#include "fw_internal.h"

#include "stereowalk/regmap/camera_regs.h"

#define CAMERA_RESET_MS 2u /* the sensor needs 1 ms; the counter may tick just after the write */

static FW_XDATA uint8_t restarting[LINK_CAMERA_COUNT];
static FW_XDATA uint16_t restart_at[LINK_CAMERA_COUNT];

void fw_camera_init(void) {
  uint8_t i;
  for (i = 0; i < LINK_CAMERA_COUNT; ++i) restarting[i] = 0;
}

void fw_camera_poll(void) {
  uint8_t i;
  for (i = 0; i < LINK_CAMERA_COUNT; ++i)
    if (restarting[i] && (uint16_t)(hal_millis() - restart_at[i]) >= CAMERA_RESET_MS)
      restarting[i] = 0;
}

/* LINK_OK when the sensor may be addressed now. */
static uint8_t ready(uint8_t sensor) {
  if (sensor >= LINK_CAMERA_COUNT) return LINK_NACK_BAD_ADDRESS;
  if (restarting[sensor]) {
    if ((uint16_t)(hal_millis() - restart_at[sensor]) < CAMERA_RESET_MS) return LINK_NACK_BUSY;
    restarting[sensor] = 0;
  }
  return LINK_OK;
}

uint8_t fw_camera_read(uint8_t sensor, uint8_t reg, uint8_t *value) {
  const uint8_t status = ready(sensor);
  if (status != LINK_OK) return status;
  if (!CAMERA_REG_IS_MAPPED(reg)) return LINK_NACK_BAD_ADDRESS;
  return hal_sccb_read((uint8_t)LINK_CAMERA_SCCB_ADDRESS(sensor), reg, value) ? LINK_OK
                                                                               : LINK_NACK_DEVICE;
}

uint8_t fw_camera_write(uint8_t sensor, uint8_t reg, uint8_t value) {
  const uint8_t status = ready(sensor);
  if (status != LINK_OK) return status;
  if (!CAMERA_REG_IS_MAPPED(reg)) return LINK_NACK_BAD_ADDRESS;
  if (!CAMERA_REG_IS_WRITABLE(reg)) return LINK_NACK_READ_ONLY;
  if (!CAMERA_REG_WRITE_OK(reg, value)) return LINK_NACK_OUT_OF_RANGE;
  if (!hal_sccb_write((uint8_t)LINK_CAMERA_SCCB_ADDRESS(sensor), reg, value))
    return LINK_NACK_DEVICE;
  if (reg == CAMERA_REG_CTRL && (value & CAMERA_CTRL_SOFT_RESET_MASK) != 0u) {
    restarting[sensor] = 1;
    restart_at[sensor] = hal_millis();
  }
  return LINK_OK;
}
