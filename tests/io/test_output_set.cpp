// SPDX-License-Identifier: Apache-2.0
// io::OutputSet: files appear only at commit; names may hold folders, and files of the same name
// in different folders do not share a temporary.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "stereowalk/io/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;
namespace io = stereowalk::io;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(OutputSet, FilesInFoldersAppearAtCommit) {
  const fs::path dir = fs::temp_directory_path() / "stereowalk_output_set_commit";
  fs::remove_all(dir);
  {
    io::OutputSet set(dir);
    set.add("a/x.txt", [](const fs::path& p) { write(p, "a"); });
    set.add("b/x.txt", [](const fs::path& p) { write(p, "b"); });
    set.add("top.txt", [](const fs::path& p) { write(p, "top"); });
    EXPECT_FALSE(fs::exists(dir / "a/x.txt"));
    set.commit();
  }
  EXPECT_EQ(slurp(dir / "a/x.txt"), "a");
  EXPECT_EQ(slurp(dir / "b/x.txt"), "b");
  EXPECT_EQ(slurp(dir / "top.txt"), "top");
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 3) << "no temporaries left";
  fs::remove_all(dir);
}

TEST(OutputSet, NothingChangesWithoutCommit) {
  const fs::path dir = fs::temp_directory_path() / "stereowalk_output_set_abort";
  fs::remove_all(dir);
  fs::create_directories(dir / "a");
  write(dir / "a/x.txt", "old");
  try {
    io::OutputSet set(dir);
    set.add("a/x.txt", [](const fs::path& p) { write(p, "new"); });
    set.add("b/y.txt", [](const fs::path&) { throw std::runtime_error("disk full"); });
    set.commit();
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(slurp(dir / "a/x.txt"), "old");
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1) << "temporaries removed";
  fs::remove_all(dir);
}

}  // namespace
