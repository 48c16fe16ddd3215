// SPDX-License-Identifier: Apache-2.0
// The 8051 side of rtl/stereo_mcu_bus.sv for co-simulation: a cycle-stepped agent that runs
// queued MOVX reads and writes on a Verilated model's mcu_* pins, so that a testbench can keep
// streaming pixels while bus cycles run.
//
//   McuBusDriver<Vtop> bus;           // strobes of 8 clk_i cycles
//   bus.queue_write(STEREO_REG_SCRATCH, 0x5A);
//   bus.queue_read(STEREO_REG_SCRATCH);
//   while (!bus.idle()) { bus.drive(top); /* other inputs */ clock(top); bus.sample(top); }
//   bus.completed_reads();            // {0x5A}
//
// One bus cycle, in clk_i cycles (one drive() call each; see McuBusTiming): `gap` with /CS high
// (its last kMcuMinQuietCycles with /RD and /WR high), `cs_setup` with /CS low and the address
// (and write data) driven, `strobe` with /RD or /WR low, `hold` with /CS, address and data
// still held. The timing the module needs is in its header; the constants below are those
// numbers, and every timing is checked against them when queued.
//
// Top: a Verilated model with the ports mcu_cs_ni, mcu_rd_ni, mcu_wr_ni, mcu_addr_i, mcu_data_i
// (inputs) and mcu_data_o, mcu_data_oe_o (outputs).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace stereowalk::cosim {

// What rtl/stereo_mcu_bus.sv requires of the MCU, in clk_i cycles.
inline constexpr int kMcuMinStrobeCycles = 6;  // /RD or /WR low
inline constexpr int kMcuMinQuietCycles = 2;   // /RD and /WR high between cycles, and around
                                               // /CS falling and rising

// One bus cycle's timing in clk_i cycles.
struct McuBusTiming {
  int gap = kMcuMinQuietCycles;  // /CS high before the cycle (>= kMcuMinQuietCycles)
  int cs_setup = 1;              // /CS low, address and data driven, before the strobe (>= 0)
  int strobe = 8;                // /RD or /WR low (>= kMcuMinStrobeCycles)
  int hold = 1;                  // /CS, address and data held after the strobe (>= 0)
};

// Throws std::invalid_argument if the timing is below what the module requires.
inline void check_timing(const McuBusTiming& t) {
  if (t.gap < kMcuMinQuietCycles || t.cs_setup < 0 || t.strobe < kMcuMinStrobeCycles ||
      t.hold < 0)
    throw std::invalid_argument(
        "McuBusTiming: gap " + std::to_string(t.gap) + " (min " +
        std::to_string(kMcuMinQuietCycles) + "), cs_setup " + std::to_string(t.cs_setup) +
        " (min 0), strobe " + std::to_string(t.strobe) + " (min " +
        std::to_string(kMcuMinStrobeCycles) + "), hold " + std::to_string(t.hold) + " (min 0)");
}

template <class Top>
class McuBusDriver {
 public:
  // strobe_cycles: how long /RD or /WR stay low (>= kMcuMinStrobeCycles).
  explicit McuBusDriver(int strobe_cycles = 8) {
    McuBusTiming t;
    t.strobe = strobe_cycles;
    set_timing(t);
  }

  // The timing of the cycles queued from now on.
  void set_timing(const McuBusTiming& timing) {
    check_timing(timing);
    timing_ = timing;
  }
  const McuBusTiming& timing() const { return timing_; }

  void queue_write(std::uint8_t addr, std::uint8_t data) { queue_write(addr, data, timing_); }
  void queue_write(std::uint8_t addr, std::uint8_t data, const McuBusTiming& timing) {
    check_timing(timing);
    queue_.push_back({false, addr, data, timing});
  }
  // The byte read lands in completed_reads(), in the order of the reads.
  void queue_read(std::uint8_t addr) { queue_read(addr, timing_); }
  void queue_read(std::uint8_t addr, const McuBusTiming& timing) {
    check_timing(timing);
    queue_.push_back({true, addr, 0, timing});
  }

  // Other devices on the bus: while /CS is high, except for kMcuMinQuietCycles after it rose and
  // before it falls, /RD, /WR, address and data take random values every cycle.
  void set_foreign_traffic(bool on, std::uint64_t seed = 1) {
    foreign_ = on;
    rng_.seed(seed);
  }

  // The pins of an MCU that leaves the bus alone: /CS, /RD, /WR high. For the model's inputs
  // before its reset is released.
  static void release_bus(Top& top) {
    top.mcu_cs_ni = 1;
    top.mcu_rd_ni = 1;
    top.mcu_wr_ni = 1;
    top.mcu_addr_i = 0;
    top.mcu_data_i = 0;
  }

  // Sets the mcu_* inputs for the next rising edge; call once before each edge.
  void drive(Top& top) {
    if (phase_ == Phase::kIdle && !queue_.empty()) {
      current_ = queue_.front();
      queue_.pop_front();
      enter(Phase::kGap);
    }
    driving_data_ = false;
    switch (phase_) {
      case Phase::kIdle:
      case Phase::kGap: {
        const bool quiet =
            cs_high_cycles_ < kMcuMinQuietCycles ||
            (phase_ == Phase::kGap && count_ >= current_.timing.gap - kMcuMinQuietCycles);
        if (cs_high_cycles_ < kMcuMinQuietCycles) ++cs_high_cycles_;
        top.mcu_cs_ni = 1;
        top.mcu_rd_ni = 1;
        top.mcu_wr_ni = 1;
        if (foreign_) {
          const auto r = rng_();
          if (!quiet) {
            top.mcu_rd_ni = static_cast<std::uint8_t>(r & 1);
            top.mcu_wr_ni = static_cast<std::uint8_t>((r >> 1) & 1);
            driving_data_ = top.mcu_wr_ni == 0;
          }
          top.mcu_addr_i = static_cast<std::uint8_t>(r >> 8);
          top.mcu_data_i = static_cast<std::uint8_t>(r >> 16);
        }
        break;
      }
      case Phase::kSetup:
      case Phase::kStrobe:
      case Phase::kHold:
        top.mcu_cs_ni = 0;
        cs_high_cycles_ = 0;
        top.mcu_addr_i = current_.addr;
        if (!current_.read) {
          top.mcu_data_i = current_.data;
          driving_data_ = true;
        } else if (foreign_) {
          top.mcu_data_i = static_cast<std::uint8_t>(rng_());  // P0 floats
        }
        top.mcu_rd_ni = static_cast<std::uint8_t>(!(phase_ == Phase::kStrobe && current_.read));
        top.mcu_wr_ni = static_cast<std::uint8_t>(!(phase_ == Phase::kStrobe && !current_.read));
        break;
    }
    ++count_;
  }

  // After the edge: the byte of a read as the MCU latches it (at /RD rising, i.e. after the
  // strobe's last edge), and the bus checks.
  void sample(const Top& top) {
    if (driving_data_ && top.mcu_data_oe_o) ++contention_cycles_;
    if (phase_ == Phase::kStrobe && current_.read && count_ == current_.timing.strobe) {
      reads_.push_back(static_cast<std::uint8_t>(top.mcu_data_o));
      if (!top.mcu_data_oe_o) ++reads_without_oe_;
    }
    if (phase_ != Phase::kIdle && count_ >= length(phase_)) advance();
  }

  // No cycle queued or running (the last one's strobe and hold are over).
  bool idle() const { return phase_ == Phase::kIdle && queue_.empty(); }
  std::size_t queued() const { return queue_.size(); }

  const std::vector<std::uint8_t>& completed_reads() const { return reads_; }
  void clear_reads() { reads_.clear(); }

  // Checks of the engine's side of the bus. Cycles in which the MCU drove P0 (a write, or a
  // foreign write) while mcu_data_oe_o was high after the edge:
  long contention_cycles() const { return contention_cycles_; }
  // Reads whose byte was latched while mcu_data_oe_o was low:
  long reads_without_oe() const { return reads_without_oe_; }

 private:
  enum class Phase { kIdle, kGap, kSetup, kStrobe, kHold };
  struct Cycle {
    bool read;
    std::uint8_t addr;
    std::uint8_t data;
    McuBusTiming timing;
  };

  int length(Phase p) const {
    switch (p) {
      case Phase::kGap: return current_.timing.gap;
      case Phase::kSetup: return current_.timing.cs_setup;
      case Phase::kStrobe: return current_.timing.strobe;
      case Phase::kHold: return current_.timing.hold;
      case Phase::kIdle: break;
    }
    return 0;
  }
  void enter(Phase p) {
    phase_ = p;
    count_ = 0;
    if (phase_ != Phase::kIdle && length(phase_) == 0) advance();  // empty setup or hold
  }
  void advance() {
    switch (phase_) {
      case Phase::kGap: enter(Phase::kSetup); break;
      case Phase::kSetup: enter(Phase::kStrobe); break;
      case Phase::kStrobe: enter(Phase::kHold); break;
      case Phase::kHold:
      case Phase::kIdle: enter(Phase::kIdle); break;
    }
  }

  McuBusTiming timing_;
  std::deque<Cycle> queue_;
  Cycle current_{};
  Phase phase_ = Phase::kIdle;
  int count_ = 0;
  int cs_high_cycles_ = kMcuMinQuietCycles;  // since /CS rose, up to kMcuMinQuietCycles
  bool driving_data_ = false;
  bool foreign_ = false;
  std::mt19937_64 rng_;
  std::vector<std::uint8_t> reads_;
  long contention_cycles_ = 0;
  long reads_without_oe_ = 0;
};

}  // namespace stereowalk::cosim
