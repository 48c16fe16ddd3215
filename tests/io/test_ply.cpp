// SPDX-License-Identifier: Apache-2.0
// io::write_ply / read_ply: a cloud reads back bit for bit; broken files are refused naming the
// file.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stereowalk/io/io_error.hpp"
#include "stereowalk/io/ply.hpp"

namespace {

namespace fs = std::filesystem;
namespace io = stereowalk::io;

class PlyFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("stereowalk_ply_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(PlyFile, RoundTrip) {
  std::vector<io::PlyPoint> cloud;
  for (int i = 0; i < 1000; ++i)
    cloud.push_back({{0.001f * i, -0.5f + 0.002f * i, 1e-7f * i * i},
                     {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(255 - i % 256),
                      static_cast<std::uint8_t>(i * 7)}});
  io::write_ply(dir_ / "c.ply", cloud);
  const auto back = io::read_ply(dir_ / "c.ply");
  ASSERT_EQ(back.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_EQ(back[i].position, cloud[i].position) << i;
    EXPECT_EQ(back[i].colour, cloud[i].colour) << i;
  }
  io::write_ply(dir_ / "empty.ply", {});
  EXPECT_TRUE(io::read_ply(dir_ / "empty.ply").empty());
}

TEST_F(PlyFile, ReadsAscii) {
  std::ofstream(dir_ / "a.ply") << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                   "property float y\nproperty float z\nproperty uchar red\n"
                                   "property uchar green\nproperty uchar blue\nend_header\n"
                                   "1 2 3 10 20 30\n-1.5 0 0.25 255 0 7\n";
  const auto p = io::read_ply(dir_ / "a.ply");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1].position[0], -1.5f);
  EXPECT_EQ(p[1].colour.b, 7);
}

TEST_F(PlyFile, RefusesBrokenFiles) {
  const auto refused = [&](const std::string& name, const std::string& text,
                           const std::string& expect) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    try {
      io::read_ply(dir_ / name);
      ADD_FAILURE() << name << " was accepted";
    } catch (const io::IoError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(name), std::string::npos) << what;
      EXPECT_NE(what.find(expect), std::string::npos) << what;
    }
  };
  refused("missing.ply", "", "not a PLY");
  refused("noheader.ply", "ply\nformat ascii 1.0\nelement vertex 1\n", "end_header");
  refused("bare.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty\nend_header\n",
          "properties");
  refused("colour.ply",
          "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
          "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
          "end_header\n0 0 0 300 0 0\n",
          "out of 0..255");
  refused("props.ply",
          "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
          "properties");
  std::vector<io::PlyPoint> one{{{1, 2, 3}, {1, 2, 3}}};
  io::write_ply(dir_ / "t.ply", one);
  std::string bytes;
  {
    std::ifstream in(dir_ / "t.ply", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  refused("truncated.ply", bytes.substr(0, bytes.size() - 2), "truncated");
  EXPECT_THROW(io::read_ply(dir_ / "does_not_exist.ply"), io::IoError);
  EXPECT_THROW(io::write_ply(dir_ / "no" / "dir.ply", one), io::IoError);
}

}  // namespace
