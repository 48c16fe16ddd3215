// SPDX-License-Identifier: Apache-2.0
// The seed of a randomized test: STEREOWALK_TEST_SEED if set, else the test's fallback; always
// printed so that a failure can be repeated.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>

namespace stereowalk::test {

inline std::uint64_t test_seed(std::uint64_t fallback) {
  std::uint64_t seed = fallback;
  if (const char* env = std::getenv("STEREOWALK_TEST_SEED"); env != nullptr && *env != '\0')
    seed = std::stoull(env, nullptr, 0);
  std::cout << "seed " << seed << " (set STEREOWALK_TEST_SEED to repeat)\n";
  return seed;
}

}  // namespace stereowalk::test
