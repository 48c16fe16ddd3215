// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/eval/stereo_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>

#include <opencv2/core.hpp>

#include "stereowalk/io/image_io.hpp"
#include "stereowalk/io/io_error.hpp"
#include "stereowalk/io/pfm.hpp"

namespace stereowalk::eval {

namespace fs = std::filesystem;

namespace {

constexpr const char* kNeeds =
    "every scene folder needs left.png|ppm, right.png|ppm, gt.png|pgm|pfm and nonocc.png";

// FileStorage wants a "%YAML:1.0" first line; a file without one is read as if it had it (the
// line numbers of parse errors are the file's own).
cv::FileStorage open_yaml(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::IoError(path, "cannot be read");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  int added_lines = 0;
  if (text.rfind("%YAML", 0) != 0) {
    text = "%YAML:1.0\n" + text;
    added_lines = 1;
  }
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    // Parse errors come as func = "(LINE): what".
    std::string what = e.func.empty() ? e.msg : e.func;
    if (what.size() > 2 && what[0] == '(') {
      const auto close = what.find("): ");
      if (close != std::string::npos) {
        try {
          const int line = std::stoi(what.substr(1, close - 1)) - added_lines;
          what = "line " + std::to_string(line) + ": " + what.substr(close + 3);
        } catch (const std::exception&) {
        }
      }
    }
    throw io::IoError(path, "not valid YAML: " + what);
  }
  if (!fs.isOpened()) throw io::IoError(path, "cannot be read as YAML");
  return fs;
}

std::string describe(const cv::FileNode& n) {
  if (n.isString()) return "'" + static_cast<std::string>(n) + "'";
  if (n.isInt() || n.isReal()) {
    std::ostringstream s;
    s << static_cast<double>(n);
    return s.str();
  }
  if (n.isSeq()) return "a list";
  if (n.isMap()) return "a map";
  return "empty";
}

double positive_scale(const cv::FileNode& n, const fs::path& path, const std::string& key) {
  const double v = (n.isInt() || n.isReal()) ? static_cast<double>(n) : std::nan("");
  if (!(std::isfinite(v) && v > 0))
    throw io::IoError(path, "'" + key + "' must be a positive number, not " + describe(n));
  return v;
}

// The keys of a map node, each once; anything but `allowed` is refused.
std::vector<std::string> checked_keys(const cv::FileNode& n, const fs::path& path,
                                      const std::string& where,
                                      const std::vector<std::string>& allowed) {
  std::vector<std::string> keys = n.keys();
  std::vector<std::string> seen;
  for (const std::string& k : keys) {
    if (std::find(seen.begin(), seen.end(), k) != seen.end())
      throw io::IoError(path, "'" + where + k + "' appears twice");
    seen.push_back(k);
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string known;
      for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
      throw io::IoError(path, "'" + where + k + "' is not a key of dataset.yaml (known: " +
                                  known + ")");
    }
  }
  return keys;
}

fs::path find_file(const fs::path& scene, const char* stem, std::vector<const char*> extensions) {
  std::error_code ec;
  for (const char* ext : extensions) {
    const fs::path p = scene / (std::string(stem) + ext);
    if (fs::is_regular_file(p, ec)) return p;
  }
  std::string others;
  for (std::size_t i = 1; i < extensions.size(); ++i)
    others += std::string(i == 1 ? " (nor " : ", ") + stem + extensions[i];
  if (!others.empty()) others += ")";
  throw io::IoError(scene / (std::string(stem) + extensions.front()),
                    "no such file" + others + ": " + kNeeds);
}

template <typename T>
void check_size(const Plane<T>& p, const Plane<std::uint8_t>& left, const fs::path& path,
                const fs::path& left_path) {
  if (p.width() != left.width() || p.height() != left.height())
    throw io::IoError(path, std::to_string(p.width()) + "x" + std::to_string(p.height()) +
                                " pixels, but " + left_path.filename().string() + " is " +
                                std::to_string(left.width()) + "x" +
                                std::to_string(left.height()));
}

}  // namespace

std::vector<StereoSceneFiles> read_stereo_dataset(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw io::IoError(dir, "no such directory");
  const fs::path yaml = dir / "dataset.yaml";
  if (!fs::is_regular_file(yaml, ec))
    throw io::IoError(yaml, "no such file (a dataset folder has one, at least `scale: N`: "
                            "8/16-bit ground truth / N = disparity in px)");
  const cv::FileStorage doc = open_yaml(yaml);
  const cv::FileNode root = doc.root();
  if (root.empty() || root.isNone())
    throw io::IoError(yaml, "empty (expected at least `scale: N`)");
  if (!root.isMap())
    throw io::IoError(yaml, "expected keys (scale, scenes), not " + describe(root));
  checked_keys(root, yaml, "", {"scale", "scenes"});
  std::optional<double> scale;
  if (!root["scale"].empty()) scale = positive_scale(root["scale"], yaml, "scale");

  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory(ec) && !name.empty() && name[0] != '.') names.push_back(name);
  }
  if (ec) throw io::IoError(dir, "cannot list: " + ec.message());
  if (names.empty()) throw io::IoError(dir, "no scene folders (" + std::string(kNeeds) + ")");
  std::sort(names.begin(), names.end());

  std::map<std::string, double> overrides;
  const cv::FileNode scenes = root["scenes"];
  if (!scenes.empty() && !scenes.isNone()) {
    if (!scenes.isMap())
      throw io::IoError(yaml, "'scenes' must map scene names to {scale: N}, not " +
                                  describe(scenes));
    for (const std::string& name : checked_keys(scenes, yaml, "scenes.", {})) {
      const std::string where = "scenes." + name;
      if (std::find(names.begin(), names.end(), name) == names.end())
        throw io::IoError(yaml, "'" + where + "': no scene folder " + (dir / name).string());
      const cv::FileNode n = scenes[name];
      if (!n.isMap())
        throw io::IoError(yaml, "'" + where + "' must be {scale: N}, not " + describe(n));
      checked_keys(n, yaml, where + ".", {"scale"});
      if (!n["scale"].empty()) overrides[name] = positive_scale(n["scale"], yaml, where + ".scale");
    }
  }

  std::vector<StereoSceneFiles> out;
  for (const std::string& name : names) {
    const fs::path s = dir / name;
    StereoSceneFiles f;
    f.name = name;
    f.left = find_file(s, "left", {".png", ".ppm"});
    f.right = find_file(s, "right", {".png", ".ppm"});
    f.truth = find_file(s, "gt", {".png", ".pgm", ".pfm"});
    f.mask = find_file(s, "nonocc", {".png"});
    if (f.truth.extension() != ".pfm") {
      const auto o = overrides.find(name);
      if (o != overrides.end()) f.truth_scale = o->second;
      else if (scale) f.truth_scale = *scale;
      else
        throw io::IoError(yaml, "no 'scale' for scene '" + name + "' (its " +
                                    f.truth.filename().string() +
                                    " is 8/16-bit): add `scale: N` or `scenes: {" + name +
                                    ": {scale: N}}`");
    }
    out.push_back(f);
  }
  return out;
}

Plane<float> load_truth(const fs::path& path, double scale) {
  if (path.extension() == ".pfm") return io::read_pfm(path);
  const Plane<std::uint16_t> raw = io::read_gray16(path);
  Plane<float> out(raw.width(), raw.height(), std::numeric_limits<float>::infinity());
  for (int y = 0; y < raw.height(); ++y)
    for (int x = 0; x < raw.width(); ++x)
      if (raw.at(x, y) != 0) out.at(x, y) = static_cast<float>(raw.at(x, y) / scale);
  return out;
}

Plane<std::uint8_t> load_mask(const fs::path& path) {
  const Plane<std::uint16_t> m = io::read_gray16(path);
  Plane<std::uint8_t> mask(m.width(), m.height());
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) mask.at(x, y) = m.at(x, y) != 0 ? 255 : 0;
  return mask;
}

StereoScene load_stereo_scene(const StereoSceneFiles& f) {
  StereoScene s;
  s.left = io::read_luma(f.left);
  s.right = io::read_luma(f.right);
  s.truth = load_truth(f.truth, f.truth_scale);
  s.mask = load_mask(f.mask);
  check_size(s.right, s.left, f.right, f.left);
  check_size(s.truth, s.left, f.truth, f.left);
  check_size(s.mask, s.left, f.mask, f.left);
  return s;
}

}  // namespace stereowalk::eval
