// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace stereowalk::io {

// A file could not be read or written; the message names the file and the problem.
class IoError : public std::runtime_error {
 public:
  IoError(const std::filesystem::path& path, const std::string& problem)
      : std::runtime_error(path.string() + ": " + problem) {}
};

}  // namespace stereowalk::io
