// SPDX-License-Identifier: Apache-2.0
// Shared Verilator testbench helpers: a seeded context with randomized reset, a clock, and the
// test seed (env STEREOWALK_TEST_SEED overrides the fixed default).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include <verilated.h>

#include "../common/test_seed.hpp"

#include "stereowalk/hls/fixed_point.hpp"

namespace stereowalk::rtl_test {

// The signed value of the low `bits` bits of a port.
constexpr int sign_extend(std::uint32_t value, int bits) {
  const auto mask = (std::uint32_t{1} << bits) - 1;
  const auto v = value & mask;
  return (v >> (bits - 1)) != 0 ? static_cast<int>(v) - static_cast<int>(mask) - 1
                                : static_cast<int>(v);
}

using stereowalk::test::test_seed;

// Owns the context and the model; clock() is one rising edge (inputs set before it are sampled
// at that edge, registered outputs read after it), then the falling edge. The constructor
// resets the model (valid_i low, if it has one); `init`, if given, sets its other inputs first.
template <class Model>
class Sim {
 public:
  explicit Sim(std::uint64_t seed) : Sim(seed, [](Model&) {}) {}
  template <class Init>
  Sim(std::uint64_t seed, Init&& init) : context_(std::make_unique<VerilatedContext>()) {
    context_->randReset(2);  // every register and X starts random
    context_->randSeed(static_cast<int>(seed & 0x7fffffff));
    model_ = std::make_unique<Model>(context_.get());
    model_->clk_i = 0;
    model_->rst_ni = 0;
    if constexpr (requires { model_->valid_i; }) model_->valid_i = 0;
    init(*model_);
    model_->eval();
    clock();
    clock();
    model_->rst_ni = 1;
    model_->eval();
  }
  Sim(const Sim&) = delete;
  Sim& operator=(const Sim&) = delete;
  ~Sim() { model_->final(); }

  Model& io() { return *model_; }
  void clock() {
    model_->clk_i = 1;
    model_->eval();
    context_->timeInc(1);
    model_->clk_i = 0;
    model_->eval();
    context_->timeInc(1);
  }

 private:
  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Model> model_;
};

}  // namespace stereowalk::rtl_test
