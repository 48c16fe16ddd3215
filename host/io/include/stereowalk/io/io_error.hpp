// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>

#include "stereowalk/error.hpp"

namespace stereowalk::io {

// A file could not be read or written; the message names the file and the problem.
class IoError : public Error {
 public:
  IoError(const std::filesystem::path& path, const std::string& problem)
      : Error(ErrorKind::kIo, path.string() + ": " + problem) {}
};

}  // namespace stereowalk::io
