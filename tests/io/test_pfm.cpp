// SPDX-License-Identifier: Apache-2.0
// io::read_pfm / write_pfm: round trip, and headers that lie about the data are refused before
// anything is allocated.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "stereowalk/io/io_error.hpp"
#include "stereowalk/io/pfm.hpp"

namespace {

namespace fs = std::filesystem;
namespace io = stereowalk::io;
using stereowalk::ErrorKind;

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("stereowalk_pfm_" + name);
}

TEST(Pfm, RoundTrip) {
  stereowalk::Plane<float> image(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) image.at(x, y) = x == y ? std::numeric_limits<float>::infinity()
                                                        : 0.25f * static_cast<float>(x - 2 * y);
  io::write_pfm(temp("rt.pfm"), image);
  const auto back = io::read_pfm(temp("rt.pfm"));
  ASSERT_EQ(back.width(), 7);
  ASSERT_EQ(back.height(), 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) EXPECT_EQ(back.at(x, y), image.at(x, y)) << x << "," << y;
  fs::remove(temp("rt.pfm"));
}

TEST(Pfm, AHeaderClaimingMoreThanTheFileHoldsIsRefused) {
  // 20 bytes that claim a 65536 x 65536 image (16 GiB): refused without allocating it.
  std::ofstream(temp("huge.pfm"), std::ios::binary) << "Pf\n65536 65536\n-1\n";
  try {
    io::read_pfm(temp("huge.pfm"));
    ADD_FAILURE() << "accepted";
  } catch (const io::IoError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIo);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("huge.pfm"), std::string::npos) << e.what();
  }
  std::ofstream(temp("short.pfm"), std::ios::binary) << "Pf\n4 4\n-1\n" << std::string(60, '\0');
  EXPECT_THROW(io::read_pfm(temp("short.pfm")), io::IoError);
  fs::remove(temp("huge.pfm"));
  fs::remove(temp("short.pfm"));
}

}  // namespace
