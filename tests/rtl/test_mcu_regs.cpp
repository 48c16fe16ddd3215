// SPDX-License-Identifier: Apache-2.0
// rtl/stereo_mcu_bus.sv and the generated stereo_regs.sv together (tests/rtl/tb_mcu_regs.sv),
// driven through the 8051 bus by cosim::McuBusDriver and checked every cycle against a C++
// model of the register file built from the register map's C++ view (stereo_regs.hpp).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "Vtb_mcu_regs.h"
#include "rtl_sim.hpp"
#include "stereowalk/cosim/mcu_bus_driver.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"

namespace {

namespace rm = stereowalk::regmap;
namespace cosim = stereowalk::cosim;
using Top = Vtb_mcu_regs;
using Driver = cosim::McuBusDriver<Top>;
using stereowalk::rtl_test::Sim;
using stereowalk::rtl_test::test_seed;

constexpr std::size_t kNumFields = rm::kFields.size();

// The lower-case key of a field (find_field's): "ctrl_enable", "disp_min".
std::string field_key(const rm::FieldInfo& f) {
  std::string key(f.reg);
  if (f.name != f.reg) key += "_" + std::string(f.name);
  for (char& c : key) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return key;
}

// The testbench port of a field (rw and w1p: an output, ro from hardware: an input), nullptr if
// the testbench has none (ro constants have none).
CData* field_port(Top& t, const rm::FieldInfo& f) {
  const std::string key = field_key(f);
  const std::pair<std::string_view, CData*> ports[] = {
      {"ctrl_enable", &t.ctrl_enable_o},
      {"ctrl_soft_reset", &t.ctrl_soft_reset_o},
      {"ctrl_param_hold", &t.ctrl_param_hold_o},
      {"status_in_frame", &t.status_in_frame_i},
      {"status_params_pending", &t.status_params_pending_i},
      {"status_overflow", &t.status_overflow_i},
      {"status_sync_lost", &t.status_sync_lost_i},
      {"status_params_rejected", &t.status_params_rejected_i},
      {"disp_min", &t.disp_min_o},
      {"disp_max", &t.disp_max_o},
      {"disp_offset", &t.disp_offset_o},
      {"uniqueness", &t.uniqueness_o},
      {"lr_max_diff", &t.lr_max_diff_o},
      {"reliability_min", &t.reliability_min_o},
      {"output_mode", &t.output_mode_o},
      {"frame_count_lo", &t.frame_count_lo_i},
      {"frame_count_hi", &t.frame_count_hi_i},
      {"window", &t.window_i},
      {"num_units", &t.num_units_i},
      {"scratch", &t.scratch_o},
      {"rect_ctrl_enable", &t.rect_ctrl_enable_o},
      {"map_ctrl_swap", &t.map_ctrl_swap_o},
      {"rect_status_swap_pending", &t.rect_status_swap_pending_i},
      {"rect_status_active_map", &t.rect_status_active_map_i},
      {"rect_band_rows", &t.rect_band_rows_i},
      {"map_addr_lo", &t.map_addr_lo_o},
      {"map_addr_hi", &t.map_addr_hi_o},
      {"map_data", &t.map_data_o},
  };
  for (const auto& [k, p] : ports)
    if (k == key) return p;
  return nullptr;
}

bool hw_input(const rm::FieldInfo& f) {
  return f.access == rm::Access::kReadOnly && !f.constant;
}
std::uint32_t field_mask(const rm::FieldInfo& f) { return (1u << f.width) - 1u; }
bool mapped(std::uint8_t addr) {
  for (const auto& r : rm::kRegisters)
    if (r.address == addr) return true;
  return false;
}
bool shadowed_register(std::uint8_t addr) {
  for (const auto& f : rm::kFields)
    if (f.address == addr && f.shadowed) return true;
  return false;
}

// The register file as the map describes it: rw values, w1p pulses, params_pending.
class RegisterModel {
 public:
  RegisterModel() { reset(); }
  void reset() {
    for (std::size_t i = 0; i < kNumFields; ++i) {
      value_[i] = rm::kFields[i].access == rm::Access::kReadWrite ? rm::kFields[i].reset : 0;
      pulse_[i] = false;
    }
    pending_ = false;
  }
  // The byte at addr, with the hardware's inputs `hw` (by field index).
  std::uint8_t read(std::uint8_t addr, const std::array<std::uint32_t, kNumFields>& hw) const {
    std::uint32_t byte = 0;
    for (std::size_t i = 0; i < kNumFields; ++i) {
      const auto& f = rm::kFields[i];
      if (f.address != addr) continue;
      std::uint32_t v = 0;
      if (f.access == rm::Access::kReadWrite) v = value_[i];
      if (f.access == rm::Access::kReadOnly) v = f.constant ? f.reset : hw[i];
      byte |= (v & field_mask(f)) << f.lsb;
    }
    return static_cast<std::uint8_t>(byte);
  }
  // One clock edge: a register-bus write (if any) and commit_i.
  void clock(std::optional<std::pair<std::uint8_t, std::uint8_t>> write, bool commit) {
    for (std::size_t i = 0; i < kNumFields; ++i) pulse_[i] = false;
    if (write) {
      const auto [addr, data] = *write;
      for (std::size_t i = 0; i < kNumFields; ++i) {
        const auto& f = rm::kFields[i];
        if (f.address != addr) continue;
        const std::uint32_t bits = (data >> f.lsb) & field_mask(f);
        if (f.access == rm::Access::kReadWrite) value_[i] = bits;
        if (f.access == rm::Access::kWrite1Pulse) pulse_[i] = bits != 0;
      }
    }
    if (write && shadowed_register(write->first)) {
      pending_ = true;
    } else if (commit) {
      pending_ = false;
    }
  }
  // What an output port shows after the edge: the rw value, or the w1p pulse.
  std::uint32_t output(std::size_t i) const {
    return rm::kFields[i].access == rm::Access::kWrite1Pulse ? (pulse_[i] ? 1u : 0u) : value_[i];
  }
  bool pending() const { return pending_; }

 private:
  std::array<std::uint32_t, kNumFields> value_{};
  std::array<bool, kNumFields> pulse_{};
  bool pending_ = false;
};

// The testbench, the driver and the model, stepped together; every mismatch is counted (and
// the first ones printed).
class Bench {
 public:
  explicit Bench(std::uint64_t seed)
      : sim_(seed, [](Top& t) {
          Driver::release_bus(t);
          t.commit_i = 0;
        }),
        rng_(seed) {
    for (std::size_t i = 0; i < kNumFields; ++i) {
      const auto& f = rm::kFields[i];
      hw_[i] = hw_input(f) ? f.reset : 0;
      CData* p = field_port(top(), f);
      if (p == nullptr && !(f.access == rm::Access::kReadOnly && f.constant))
        fail("the testbench has no port for field " + field_key(f));
    }
    apply_inputs();
    top().eval();
    check_outputs();
  }

  Top& top() { return sim_.io(); }
  Driver& bus() { return bus_; }
  RegisterModel& model() { return model_; }
  long errors() const { return errors_; }
  long cycles() const { return cycles_; }
  // The hardware-driven ro inputs, by field index.
  std::array<std::uint32_t, kNumFields>& hw() { return hw_; }
  // Cycles each w1p output was seen high, by field index.
  const std::array<long, kNumFields>& pulses() const { return pulses_; }
  // The cycle index (cycles()) of the last register-bus write.
  long last_write_cycle() const { return last_write_cycle_; }

  void queue_write(std::uint8_t addr, std::uint8_t data,
                   std::optional<cosim::McuBusTiming> t = std::nullopt) {
    t ? bus_.queue_write(addr, data, *t) : bus_.queue_write(addr, data);
    ops_.push_back({false, addr, data});
  }
  void queue_read(std::uint8_t addr, std::optional<cosim::McuBusTiming> t = std::nullopt) {
    t ? bus_.queue_read(addr, *t) : bus_.queue_read(addr);
    ops_.push_back({true, addr, 0});
  }

  // One clk_i cycle. commit: commit_i this cycle; commit_with_write: commit_i in the cycle in
  // which the register bus writes (if it does).
  void step(bool commit = false, bool commit_with_write = false) {
    bus_.drive(top());
    apply_inputs();
    top().commit_i = commit;
    top().eval();
    std::optional<std::pair<std::uint8_t, std::uint8_t>> write;
    if (top().bus_wr_o) {
      write.emplace(static_cast<std::uint8_t>(top().bus_addr_o),
                    static_cast<std::uint8_t>(top().bus_wdata_o));
      expect_op(false, write->first, write->second);
      last_write_cycle_ = cycles_;
      if (commit_with_write) {
        commit = true;
        top().commit_i = 1;
        top().eval();
      }
    }
    if (top().bus_rd_o) {
      expect_op(true, static_cast<std::uint8_t>(top().bus_addr_o), 0);
      // the byte read is the register in this cycle (captured by stereo_mcu_bus)
      reads_.push_back(model_.read(static_cast<std::uint8_t>(top().bus_addr_o), hw_));
    }
    if (top().bus_wr_o && top().bus_rd_o) fail("bus_wr_o and bus_rd_o in the same cycle");
    model_.clock(write, commit);
    sim_.clock();
    bus_.sample(top());
    ++cycles_;
    if (top().mcu_data_oe_o && top().mcu_cs_ni) fail("mcu_data_oe_o while /CS is high");
    if (top().mcu_data_oe_o && top().mcu_rd_ni) fail("mcu_data_oe_o while /RD is high");
    check_outputs();
  }

  // Runs until the driver has finished every queued cycle; then each one has made exactly one
  // register-bus cycle and the bytes read are the model's.
  void run_until_idle(long max_cycles = 1'000'000) {
    for (long n = 0; !bus_.idle(); ++n) {
      if (n == max_cycles) {
        fail("the bus driver did not finish");
        return;
      }
      step();
    }
    check_reads();
  }
  void check_reads() {
    if (!ops_.empty()) fail(std::to_string(ops_.size()) + " bus cycles made no register-bus cycle");
    ops_.clear();
    if (bus_.completed_reads() != reads_) {
      std::ostringstream s;
      s << "read bytes differ (" << bus_.completed_reads().size() << " read, " << reads_.size()
        << " expected):";
      for (std::size_t i = 0; i < std::min(reads_.size(), bus_.completed_reads().size()); ++i)
        if (bus_.completed_reads()[i] != reads_[i]) {
          s << " #" << i << " got 0x" << std::hex << int(bus_.completed_reads()[i]) << " want 0x"
            << int(reads_[i]) << std::dec;
          break;
        }
      fail(s.str());
    }
    if (bus_.contention_cycles() != 0)
      fail(std::to_string(bus_.contention_cycles()) + " cycles of contention on P0");
    if (bus_.reads_without_oe() != 0)
      fail(std::to_string(bus_.reads_without_oe()) + " reads latched with mcu_data_oe_o low");
    bus_.clear_reads();
    reads_.clear();
  }

  void write(std::uint8_t addr, std::uint8_t data) {
    queue_write(addr, data);
    run_until_idle();
  }
  std::uint8_t read(std::uint8_t addr) {
    queue_read(addr);
    bus_.clear_reads();
    reads_.clear();
    for (long n = 0; !bus_.idle() && n < 1'000'000; ++n) step();
    const std::uint8_t got = bus_.completed_reads().empty() ? 0 : bus_.completed_reads().back();
    check_reads();
    return got;
  }
  void idle_cycles(int n) {
    for (int i = 0; i < n; ++i) step();
  }

  // rst_ni low (asynchronously: the outputs are the reset values before any edge), two edges,
  // rst_ni high. The bus stays released.
  void reset() {
    Driver::release_bus(top());
    top().rst_ni = 0;
    top().eval();
    model_.reset();
    check_outputs();
    sim_.clock();
    sim_.clock();
    top().rst_ni = 1;
    top().eval();
    check_outputs();
  }

  void fail(const std::string& what) {
    if (errors_++ < 20) ADD_FAILURE() << "cycle " << cycles_ << ": " << what;
  }

 private:
  struct Op {
    bool read;
    std::uint8_t addr;
    std::uint8_t data;
  };

  void apply_inputs() {
    for (std::size_t i = 0; i < kNumFields; ++i)
      if (hw_input(rm::kFields[i]))
        if (CData* p = field_port(top(), rm::kFields[i]); p != nullptr)
          *p = static_cast<CData>(hw_[i] & field_mask(rm::kFields[i]));
  }
  void expect_op(bool read, std::uint8_t addr, std::uint8_t data) {
    std::ostringstream s;
    s << (read ? "read" : "write") << " 0x" << std::hex << int(addr);
    if (!read) s << " <- 0x" << int(data);
    if (ops_.empty()) {
      fail("unexpected register-bus " + s.str());
      return;
    }
    const Op op = ops_.front();
    ops_.pop_front();
    if (op.read != read || op.addr != addr || (!read && op.data != data)) {
      std::ostringstream want;
      want << (op.read ? "read" : "write") << " 0x" << std::hex << int(op.addr);
      if (!op.read) want << " <- 0x" << int(op.data);
      fail("register-bus " + s.str() + ", expected " + want.str());
    }
  }
  void check_outputs() {
    for (std::size_t i = 0; i < kNumFields; ++i) {
      const auto& f = rm::kFields[i];
      if (f.access == rm::Access::kReadOnly) continue;
      const CData* p = field_port(top(), f);
      if (p == nullptr) continue;
      if (*p != model_.output(i))
        fail(field_key(f) + "_o is " + std::to_string(*p) + ", expected " +
             std::to_string(model_.output(i)));
      if (f.access == rm::Access::kWrite1Pulse && *p != 0) ++pulses_[i];
    }
    if (top().params_pending_o != model_.pending())
      fail("params_pending_o is " + std::to_string(top().params_pending_o));
  }

  Sim<Top> sim_;
  std::mt19937_64 rng_;
  Driver bus_;
  RegisterModel model_;
  std::array<std::uint32_t, kNumFields> hw_{};
  std::array<long, kNumFields> pulses_{};
  std::deque<Op> ops_;
  std::vector<std::uint8_t> reads_;
  long errors_ = 0;
  long cycles_ = 0;
  long last_write_cycle_ = -1;
};

// The byte a register reads right after reset (hardware inputs at their reset values).
std::uint8_t reset_byte(std::uint8_t addr) {
  std::uint32_t byte = 0;
  for (const auto& f : rm::kFields)
    if (f.address == addr && f.access != rm::Access::kWrite1Pulse) byte |= f.reset << f.lsb;
  return static_cast<std::uint8_t>(byte);
}

TEST(McuRegs, EveryFieldHasItsPort) {
  Bench b(1);
  for (const auto& f : rm::kFields) {
    const bool constant = f.access == rm::Access::kReadOnly && f.constant;
    EXPECT_EQ(field_port(b.top(), f) != nullptr, !constant) << field_key(f);
  }
  EXPECT_EQ(b.errors(), 0);
}

TEST(McuRegs, EveryRegisterReadsItsResetValue) {
  const std::uint64_t seed = test_seed(11);
  Bench b(seed);
  for (int a = 0; a < 256; ++a) {
    const auto addr = static_cast<std::uint8_t>(a);
    EXPECT_EQ(int(b.read(addr)), int(reset_byte(addr))) << "address " << a;
  }
  // Write everything, reset again: the reset values come back.
  std::mt19937_64 rng(seed);
  for (const auto& r : rm::kRegisters) b.write(r.address, static_cast<std::uint8_t>(rng()));
  b.reset();
  for (const auto& r : rm::kRegisters)
    EXPECT_EQ(int(b.read(r.address)), int(reset_byte(r.address))) << r.name;
  EXPECT_EQ(b.errors(), 0);
}

TEST(McuRegs, RwFieldsWriteAndReadBackMasked) {
  Bench b(test_seed(12));
  for (const auto& r : rm::kRegisters) {
    bool has_rw = false;
    for (const auto& f : rm::kFields) has_rw |= f.address == r.address &&
                                                 f.access == rm::Access::kReadWrite;
    if (!has_rw) continue;
    for (int v = 0; v < 256; ++v) {
      b.write(r.address, static_cast<std::uint8_t>(v));
      std::uint32_t want = 0;
      for (std::size_t i = 0; i < kNumFields; ++i) {
        const auto& f = rm::kFields[i];
        if (f.address != r.address) continue;
        const std::uint32_t bits = (static_cast<std::uint32_t>(v) >> f.lsb) & field_mask(f);
        if (f.access == rm::Access::kReadWrite) {
          EXPECT_EQ(*field_port(b.top(), f), bits) << field_key(f) << " after writing " << v;
          want |= bits << f.lsb;
        } else if (f.access == rm::Access::kReadOnly) {
          want |= (f.constant ? f.reset : b.hw()[i]) << f.lsb;
        }
      }
      ASSERT_EQ(int(b.read(r.address)), int(want)) << r.name << " after writing " << v;
    }
  }
  EXPECT_EQ(b.errors(), 0);
}

TEST(McuRegs, ReadOnlyFieldsShowTheirInputsAndIgnoreWrites) {
  const std::uint64_t seed = test_seed(13);
  std::mt19937_64 rng(seed);
  Bench b(seed);
  for (const auto& r : rm::kRegisters) {
    bool all_ro = true;
    for (const auto& f : rm::kFields)
      if (f.address == r.address) all_ro &= f.access == rm::Access::kReadOnly;
    if (!all_ro) continue;
    for (int trial = 0; trial < 40; ++trial) {
      // walking ones, then random values on the hardware inputs
      for (std::size_t i = 0; i < kNumFields; ++i) {
        const auto& f = rm::kFields[i];
        if (!hw_input(f)) continue;
        b.hw()[i] = trial < f.width ? (1u << trial) : static_cast<std::uint32_t>(rng()) &
                                                          field_mask(f);
      }
      const auto before = b.model().read(r.address, b.hw());
      b.write(r.address, static_cast<std::uint8_t>(trial % 2 == 0 ? 0xFF : rng()));
      EXPECT_EQ(int(b.read(r.address)), int(before)) << r.name;  // outputs: checked by the bench
    }
  }
  EXPECT_FALSE(b.top().params_pending_o);
  EXPECT_EQ(b.errors(), 0);
}

TEST(McuRegs, Write1PulsesOncePerWriteOfOne) {
  Bench b(test_seed(14));
  for (std::size_t i = 0; i < kNumFields; ++i) {
    const auto& f = rm::kFields[i];
    if (f.access != rm::Access::kWrite1Pulse) continue;
    long expected = b.pulses()[i];
    for (int v = 0; v < 256; ++v) {
      const bool one = ((v >> f.lsb) & 1) != 0;
      b.write(f.address, static_cast<std::uint8_t>(v));
      b.idle_cycles(3);
      expected += one ? 1 : 0;
      ASSERT_EQ(b.pulses()[i], expected) << field_key(f) << " after writing " << v;
      EXPECT_EQ((b.read(f.address) >> f.lsb) & 1, 0) << field_key(f) << " reads 1";
    }
    // back to back: one pulse per write
    for (int n = 0; n < 5; ++n) b.queue_write(f.address, static_cast<std::uint8_t>(1u << f.lsb));
    b.run_until_idle();
    b.idle_cycles(3);
    EXPECT_EQ(b.pulses()[i], expected + 5) << field_key(f);
  }
  EXPECT_EQ(b.errors(), 0);
}

TEST(McuRegs, UnmappedAddressesReadZeroAndIgnoreWrites) {
  const std::uint64_t seed = test_seed(15);
  std::mt19937_64 rng(seed);
  Bench b(seed);
  for (int a = 0; a < 256; ++a) {
    const auto addr = static_cast<std::uint8_t>(a);
    if (mapped(addr)) continue;
    b.write(addr, static_cast<std::uint8_t>(rng() | 1));  // the bench checks every output
    EXPECT_EQ(int(b.read(addr)), 0) << "address " << a;
  }
  EXPECT_FALSE(b.top().params_pending_o);
  EXPECT_EQ(b.errors(), 0);
}

TEST(McuRegs, ParamsPendingSetByShadowedWritesClearedByCommit) {
  Bench b(test_seed(16));
  EXPECT_FALSE(b.top().params_pending_o);
  for (const auto& r : rm::kRegisters) {
    b.write(r.address, reset_byte(r.address));
    b.idle_cycles(2);
    EXPECT_EQ(bool(b.top().params_pending_o), shadowed_register(r.address)) << r.name;
    b.step(/*commit=*/true);
    EXPECT_FALSE(b.top().params_pending_o) << r.name;
  }
  // commit_i k cycles after the register-bus write (negative: before it); a write in the
  // commit_i cycle stays pending
  const auto disp_max = rm::kDispMax.address;
  for (int k = -3; k <= 3; ++k) {
    b.step(true);  // clear
    b.queue_write(disp_max, 40);
    const long start = b.cycles();
    // the write happens at a fixed offset from the start of the bus cycle (the driver's
    // timing is fixed): find it with a dry run first
    long offset = -1;
    {
      for (long n = 0; !b.bus().idle(); ++n) {
        b.step();
        if (b.last_write_cycle() >= start && offset < 0) offset = b.last_write_cycle() - start;
      }
      b.check_reads();
    }
    ASSERT_GE(offset, 0);
    b.step(true);
    ASSERT_FALSE(b.top().params_pending_o);
    b.queue_write(disp_max, 41);
    const long start2 = b.cycles();
    while (!b.bus().idle() || b.cycles() <= start2 + offset + 4) {
      const long n = b.cycles() - start2;
      b.step(n == offset + k);
    }
    b.check_reads();
    ASSERT_EQ(b.last_write_cycle(), start2 + offset);
    EXPECT_EQ(bool(b.top().params_pending_o), k <= 0) << "commit_i " << k << " cycles after";
  }
  // commit_i in exactly the cycle of the write, by observation
  b.step(true);
  b.queue_write(disp_max, 42);
  while (!b.bus().idle()) b.step(false, /*commit_with_write=*/true);
  b.check_reads();
  EXPECT_TRUE(b.top().params_pending_o);
  b.step(true);
  EXPECT_FALSE(b.top().params_pending_o);
  EXPECT_EQ(b.errors(), 0);
}

TEST(McuRegs, ForeignTrafficWhileNotSelectedDoesNothing) {
  const std::uint64_t seed = test_seed(17);
  std::mt19937_64 rng(seed);
  Bench b(seed);
  b.bus().set_foreign_traffic(true, seed);
  for (int i = 0; i < 50000; ++i) {
    if (rng() % 16 == 0) {
      const std::size_t f = rng() % kNumFields;
      if (hw_input(rm::kFields[f])) b.hw()[f] = static_cast<std::uint32_t>(rng());
    }
    b.step();  // any register-bus cycle fails as unexpected; outputs checked against the model
  }
  EXPECT_EQ(b.bus().contention_cycles(), 0);
  EXPECT_EQ(b.errors(), 0);
}

// Random bus cycles (random strobe widths, setups, holds and gaps, at least the module's
// minimums), other devices' traffic while /CS is high, hardware inputs changing and commit_i
// pulses at random, against the model.
void random_cycles(std::uint64_t seed, bool minimum_timing, int count) {
  std::mt19937_64 rng(seed);
  Bench b(seed);
  b.bus().set_foreign_traffic(true, seed ^ 0x9e3779b97f4a7c15ull);
  auto pick = [&](int lo, int hi) { return lo + static_cast<int>(rng() % (hi - lo + 1)); };
  long reads = 0;
  long writes = 0;
  for (int n = 0; n < count;) {
    const int batch = pick(1, 8);
    for (int j = 0; j < batch; ++j, ++n) {
      cosim::McuBusTiming t;
      if (minimum_timing) {
        t = {cosim::kMcuMinQuietCycles, 0, cosim::kMcuMinStrobeCycles, 0};
      } else {
        t.gap = rng() % 4 == 0 ? pick(cosim::kMcuMinQuietCycles, 12) : cosim::kMcuMinQuietCycles;
        t.cs_setup = pick(0, 3);
        t.strobe = rng() % 4 == 0 ? pick(cosim::kMcuMinStrobeCycles, 16)
                                  : cosim::kMcuMinStrobeCycles;
        t.hold = pick(0, 3);
      }
      const auto addr = rng() % 4 == 0 ? static_cast<std::uint8_t>(rng())
                                       : rm::kRegisters[rng() % rm::kRegisters.size()].address;
      if (rng() % 2 == 0) {
        b.queue_read(addr, t);
        ++reads;
      } else {
        b.queue_write(addr, static_cast<std::uint8_t>(rng()), t);
        ++writes;
      }
    }
    while (!b.bus().idle()) {
      if (rng() % 8 == 0) {
        const std::size_t f = rng() % kNumFields;
        if (hw_input(rm::kFields[f])) b.hw()[f] = static_cast<std::uint32_t>(rng());
      }
      b.step(rng() % 32 == 0);
    }
    b.check_reads();
    for (int i = pick(0, 3) == 0 ? pick(0, 20) : 0; i > 0; --i) b.step(rng() % 32 == 0);
    if (b.errors() > 0) break;
  }
  std::cout << writes << " writes, " << reads << " reads in " << b.cycles() << " cycles\n";
  EXPECT_EQ(b.errors(), 0);
}

TEST(McuRegs, RandomBusCyclesAgainstTheModel) {
  random_cycles(test_seed(18), /*minimum_timing=*/false, 30000);
}

TEST(McuRegs, RandomBusCyclesAtTheMinimumTiming) {
  random_cycles(test_seed(19), /*minimum_timing=*/true, 20000);
}

TEST(McuBusDriver, RejectsTimingBelowTheModulesMinimum) {
  EXPECT_THROW(Driver(cosim::kMcuMinStrobeCycles - 1), std::invalid_argument);
  EXPECT_NO_THROW(Driver(cosim::kMcuMinStrobeCycles));
  Driver d;
  EXPECT_THROW(d.queue_write(0, 0, {cosim::kMcuMinQuietCycles - 1, 1, 8, 1}),
               std::invalid_argument);
  EXPECT_THROW(d.queue_read(0, {2, -1, 8, 1}), std::invalid_argument);
  EXPECT_THROW(d.queue_read(0, {2, 1, 8, -1}), std::invalid_argument);
  EXPECT_TRUE(d.idle());
}

TEST(McuBusDriver, KeepsTheBusTimingItIsGiven) {
  // /RD and /WR low for exactly `strobe` cycles, /CS around them as set.
  Bench b(test_seed(20));
  const cosim::McuBusTiming t{5, 2, 9, 3};
  b.queue_write(rm::kScratch.address, 0xA5, t);
  b.queue_read(rm::kScratch.address, t);
  std::string trace;
  while (!b.bus().idle()) {
    b.step();
    const char c = !b.top().mcu_wr_ni ? 'W' : !b.top().mcu_rd_ni ? 'R' : !b.top().mcu_cs_ni ? 'c'
                                                                                         : '-';
    trace += c;
  }
  b.check_reads();
  EXPECT_EQ(trace, "-----ccWWWWWWWWWccc-----ccRRRRRRRRRccc");
  EXPECT_EQ(b.read(rm::kScratch.address), 0xA5);
  EXPECT_EQ(b.errors(), 0);
}

}  // namespace
