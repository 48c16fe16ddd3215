// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/firmware/host_port.hpp"

#include <stdexcept>
#include <utility>
#include <vector>

#include "fw/fw_hal.h"

namespace stereowalk::firmware {
namespace {

// The one bound firmware (its C state is static too); set and cleared by Firmware only.
struct Binding {
  HostHal* hal = nullptr;
  bool irq_enabled = true;
  std::vector<std::pair<std::uint8_t, bool>> pending;  // bytes that arrived with interrupts off
};
Binding& binding() {
  static Binding b;  // NOLINT: mirrors the firmware's own static state, one instance by design
  return b;
}
HostHal& hal() {
  if (!binding().hal) throw std::logic_error("firmware HAL called with no Firmware bound");
  return *binding().hal;
}

}  // namespace

Firmware::Firmware(HostHal& h) {
  if (binding().hal) throw std::logic_error("only one Firmware may exist at a time");
  binding() = Binding{};
  binding().hal = &h;
  fw_init();
}

Firmware::~Firmware() { binding() = Binding{}; }

void Firmware::poll() { fw_poll(); }

void Firmware::uart_rx(std::uint8_t byte, bool framing_error) {
  if (!binding().irq_enabled) {
    binding().pending.emplace_back(byte, framing_error);
    return;
  }
  fw_uart_rx_isr(byte, framing_error ? 1 : 0);
}

fw_counters_t Firmware::counters() const {
  fw_counters_t c{};
  fw_get_counters(&c);
  return c;
}

}  // namespace stereowalk::firmware

using stereowalk::firmware::binding;
using stereowalk::firmware::hal;

extern "C" {

std::uint8_t hal_fpga_read(std::uint8_t address) { return hal().fpga_read(address); }
void hal_fpga_write(std::uint8_t address, std::uint8_t value) { hal().fpga_write(address, value); }
void hal_uart_send(std::uint8_t byte) { hal().uart_send(byte); }
std::uint8_t hal_sccb_write(std::uint8_t device, std::uint8_t reg, std::uint8_t value) {
  return hal().sccb_write(device, reg, value) ? 1 : 0;
}
std::uint8_t hal_sccb_read(std::uint8_t device, std::uint8_t reg, std::uint8_t* value) {
  std::uint8_t v = 0xFF;
  const bool ack = hal().sccb_read(device, reg, v);
  *value = ack ? v : 0xFF;
  return ack ? 1 : 0;
}
std::uint16_t hal_millis(void) { return hal().millis(); }
void hal_irq_disable(void) { binding().irq_enabled = false; }
void hal_irq_enable(void) {
  auto& b = binding();
  b.irq_enabled = true;
  while (!b.pending.empty()) {  // the interrupt that waited
    const auto [byte, error] = b.pending.front();
    b.pending.erase(b.pending.begin());
    fw_uart_rx_isr(byte, error ? 1 : 0);
  }
}
void hal_idle(void) { hal().idle(); }

}  // extern "C"
