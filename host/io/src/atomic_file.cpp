// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/io/atomic_file.hpp"

#include <system_error>

#include "stereowalk/io/io_error.hpp"

namespace stereowalk::io {

namespace fs = std::filesystem;

OutputSet::~OutputSet() {
  if (committed_) return;
  for (const auto& p : pending_) {
    std::error_code ec;
    fs::remove(p.tmp, ec);
  }
}

void OutputSet::add(const std::string& name,
                    const std::function<void(const fs::path&)>& write) {
  const fs::path final_path = dir_ / name;
  // A name may hold folders ("scene/disparity.pfm"): they are created here, and the temporary
  // lies beside its target, so that targets of the same name in different folders do not meet.
  const fs::path folder = final_path.parent_path();
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw IoError(folder, "cannot create directory: " + ec.message());
  // Keep the extension last: OpenCV picks the encoder from it.
  const fs::path tmp =
      folder / (".tmp-" + final_path.stem().string() + final_path.extension().string());
  pending_.push_back({tmp, final_path});
  write(tmp);
}

void OutputSet::commit() {
  for (const auto& p : pending_) {
    std::error_code ec;
    fs::rename(p.tmp, p.final_path, ec);
    if (ec) throw IoError(p.final_path, "cannot move into place: " + ec.message());
  }
  committed_ = true;
}

}  // namespace stereowalk::io
