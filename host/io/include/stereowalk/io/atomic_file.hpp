// SPDX-License-Identifier: Apache-2.0
// Writing a set of output files all-or-nothing: each goes to a temporary name next to its target
// and is renamed into place only when every file of the set was written.
#pragma once

#include <filesystem>
#include <functional>
#include <vector>

namespace stereowalk::io {

class OutputSet {
 public:
  explicit OutputSet(std::filesystem::path dir) : dir_(std::move(dir)) {}
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet();  // removes the temporaries of a set that was not committed

  // Calls write(tmp_path); the file becomes dir/name at commit(). name may contain folders
  // ("scene/disparity.pfm"); they are created at once (and stay, empty, if nothing is committed).
  void add(const std::string& name, const std::function<void(const std::filesystem::path&)>& write);
  // Creates the directory if needed and renames every temporary into place.
  void commit();
  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct Pending {
    std::filesystem::path tmp;
    std::filesystem::path final_path;
  };
  std::filesystem::path dir_;
  std::vector<Pending> pending_;
  bool committed_ = false;
};

}  // namespace stereowalk::io
