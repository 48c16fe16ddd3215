// SPDX-License-Identifier: Apache-2.0
// ROS map_server files. The YAML is the flat "key: value" form map_saver writes; it is parsed by
// hand (cv::FileStorage wants a %YAML header that map_saver's files do not have).
#include "stereowalk/mapping/map_files.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "stereowalk/io/atomic_file.hpp"
#include "stereowalk/io/io_error.hpp"

namespace stereowalk::mapping {

namespace fs = std::filesystem;

namespace {

void check_map(const GridMap& map, const char* who) {
  if (map.width < 1 || map.height < 1)
    throw std::invalid_argument(std::string(who) + ": map width and height must be positive");
  if (map.occupancy.size() !=
      static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height))
    throw std::invalid_argument(std::string(who) + ": map occupancy size is not width * height");
  if (!(std::isfinite(map.resolution) && map.resolution > 0))
    throw std::invalid_argument(std::string(who) + ": map resolution must be positive");
  if (!map.origin.allFinite())
    throw std::invalid_argument(std::string(who) + ": map origin must be finite");
}

// Shortest text that reads back as the same double.
std::string number_text(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  std::string s(buf.data(), r.ptr);
  // YAML readers (and map_server) want a float to look like one.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// Compared as floats: a cell set to 0.65f is occupied although 0.65f < 0.65.
std::uint8_t map_saver_value(float occupancy) {
  if (occupancy >= static_cast<float>(kMapServerOccupiedThresh)) return 0;
  if (occupancy >= 0.0f && occupancy <= static_cast<float>(kMapServerFreeThresh)) return 254;
  return 205;
}

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw io::IoError(path, "cannot open for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw io::IoError(path, "cannot write");
}

std::string read_file(const fs::path& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::IoError(path, std::string("cannot open ") + what);
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw io::IoError(path, std::string("cannot read ") + what);
  return std::move(s).str();
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::string_view unquote(std::string_view s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    return s.substr(1, s.size() - 2);
  return s;
}

// key -> value (and its line, for messages) of a flat YAML mapping.
struct YamlEntry {
  std::string value;
  int line = 0;
};
std::map<std::string, YamlEntry> parse_flat_yaml(const fs::path& path, const std::string& text) {
  std::map<std::string, YamlEntry> entries;
  std::istringstream lines(text);
  std::string raw;
  int line_number = 0;
  while (std::getline(lines, raw)) {
    ++line_number;
    std::string_view line = raw;
    // A comment starts at '#' outside quotes, at the line's start or after white space (as in
    // YAML: "a#b.pgm" is a name).
    char quote = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quote != 0) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
        line = line.substr(0, i);
        break;
      }
    }
    line = trim(line);
    if (line.empty() || line.starts_with("%") || line == "---" || line == "...") continue;
    const auto colon = line.find(':');
    if (colon == std::string_view::npos)
      throw io::IoError(path, "line " + std::to_string(line_number) + ": expected 'key: value'");
    const std::string key(unquote(trim(line.substr(0, colon))));
    const std::string value(unquote(trim(line.substr(colon + 1))));
    if (key.empty())
      throw io::IoError(path, "line " + std::to_string(line_number) + ": empty key");
    if (!entries.emplace(key, YamlEntry{value, line_number}).second)
      throw io::IoError(path, "line " + std::to_string(line_number) + ": duplicate key '" + key +
                                  "'");
  }
  return entries;
}

bool parse_double(std::string_view s, double& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size() && std::isfinite(out);
}

class MapYaml {
 public:
  MapYaml(fs::path path, const std::string& text)
      : path_(std::move(path)), entries_(parse_flat_yaml(path_, text)) {}

  bool has(const std::string& key) const { return entries_.contains(key); }
  const std::string& text(const std::string& key) const {
    const auto it = entries_.find(key);
    if (it == entries_.end()) throw io::IoError(path_, "missing key '" + key + "'");
    if (it->second.value.empty()) throw bad(key, "empty value");
    return it->second.value;
  }
  double number(const std::string& key) const {
    double v = 0;
    if (!parse_double(text(key), v)) throw bad(key, "not a number: '" + text(key) + "'");
    return v;
  }
  bool flag(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    const std::string& v = text(key);
    if (v == "0" || v == "false" || v == "False") return false;
    if (v == "1" || v == "true" || v == "True") return true;
    throw bad(key, "expected 0 or 1: '" + v + "'");
  }
  std::array<double, 3> triple(const std::string& key) const {
    std::string_view v = trim(text(key));
    if (v.size() < 2 || v.front() != '[' || v.back() != ']')
      throw bad(key, "expected [x, y, yaw]: '" + std::string(v) + "'");
    v = v.substr(1, v.size() - 2);
    std::array<double, 3> out{};
    std::size_t count = 0;
    while (true) {
      const auto comma = v.find(',');
      const std::string_view item = v.substr(0, comma);
      if (count == 3 || !parse_double(item, out[count]))
        throw bad(key, "expected [x, y, yaw] of three numbers: '" + text(key) + "'");
      ++count;
      if (comma == std::string_view::npos) break;
      v.remove_prefix(comma + 1);
    }
    if (count != 3) throw bad(key, "expected [x, y, yaw] of three numbers: '" + text(key) + "'");
    return out;
  }
  io::IoError bad(const std::string& key, const std::string& problem) const {
    return io::IoError(path_, "line " + std::to_string(entries_.at(key).line) + ": key '" + key +
                                  "': " + problem);
  }

 private:
  fs::path path_;
  std::map<std::string, YamlEntry> entries_;
};

// A gray image as map_server sees it: 0 .. 255 per pixel, row 0 the top.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // row-major
};

// Netpbm P2/P5 header and data; 16-bit samples are scaled to 8 bits as image loaders do.
GrayImage read_pgm(const fs::path& path, const std::string& bytes) {
  std::size_t pos = 2;
  const auto skip_space_and_comments = [&] {
    while (pos < bytes.size()) {
      const char c = bytes[pos];
      if (c == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
        ++pos;
      } else {
        break;
      }
    }
  };
  const auto header_int = [&](const char* what) {
    skip_space_and_comments();
    long long v = 0;
    const auto r = std::from_chars(bytes.data() + pos, bytes.data() + bytes.size(), v);
    if (r.ec != std::errc{}) {
      if (pos >= bytes.size()) throw io::IoError(path, std::string("truncated PGM header (") + what + ")");
      throw io::IoError(path, std::string("bad PGM header: ") + what + " is not a number");
    }
    pos = static_cast<std::size_t>(r.ptr - bytes.data());
    return v;
  };
  const bool binary = bytes[1] == '5';
  const long long width = header_int("width");
  const long long height = header_int("height");
  const long long maxval = header_int("maxval");
  if (width < 1 || height < 1 || width > 65535 || height > 65535)
    throw io::IoError(path, "bad PGM size " + std::to_string(width) + " x " +
                                std::to_string(height));
  if (maxval < 1 || maxval > 65535)
    throw io::IoError(path, "bad PGM maxval " + std::to_string(maxval));
  GrayImage image{static_cast<int>(width), static_cast<int>(height), {}};
  const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  // The samples must be there before the image is allocated (a 20-byte header can claim 4 GB):
  // at least one byte each in binary, two (digit and space) in ASCII.
  if ((bytes.size() - std::min(pos, bytes.size())) / (binary ? 1 : 2) + 1 < count)
    throw io::IoError(path, "truncated PGM: the header claims " + std::to_string(count) +
                                " pixels, the file holds fewer");
  image.pixels.resize(count);
  const auto to_8bit = [maxval](long long v) {
    return static_cast<std::uint8_t>(maxval == 255 ? v : (v * 255 + maxval / 2) / maxval);
  };
  if (binary) {
    // Exactly one whitespace byte separates maxval from the samples.
    if (pos >= bytes.size()) throw io::IoError(path, "truncated PGM (no pixel data)");
    ++pos;
    const std::size_t sample_bytes = maxval > 255 ? 2 : 1;
    if (bytes.size() - pos < count * sample_bytes)
      throw io::IoError(path, "truncated PGM: " +
                                  std::to_string((bytes.size() - pos) / sample_bytes) + " of " +
                                  std::to_string(count) + " pixels");
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
    for (std::size_t i = 0; i < count; ++i) {
      const long long v = sample_bytes == 1 ? data[i] : (data[2 * i] << 8) | data[2 * i + 1];
      if (v > maxval) throw io::IoError(path, "PGM sample above maxval");
      image.pixels[i] = to_8bit(v);
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      skip_space_and_comments();
      if (pos >= bytes.size())
        throw io::IoError(path, "truncated PGM: " + std::to_string(i) + " of " +
                                    std::to_string(count) + " pixels");
      long long v = 0;
      const auto r = std::from_chars(bytes.data() + pos, bytes.data() + bytes.size(), v);
      if (r.ec != std::errc{} || v < 0 || v > maxval)
        throw io::IoError(path, "bad PGM sample at pixel " + std::to_string(i));
      pos = static_cast<std::size_t>(r.ptr - bytes.data());
      image.pixels[i] = to_8bit(v);
    }
  }
  return image;
}

GrayImage read_map_image(const fs::path& path) {
  if (!fs::exists(path)) throw io::IoError(path, "map image missing");
  const std::string bytes = read_file(path, "map image");
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '5'))
    return read_pgm(path, bytes);
  // PNG and the rest through the image reader (colour becomes luma).
  const Plane<std::uint8_t> luma = io::read_luma(path);
  return {luma.width(), luma.height(), std::vector<std::uint8_t>(luma.data(), luma.data() + luma.size())};
}

enum class MapMode { kTrinary, kScale, kRaw };

}  // namespace

void write_map_server(const fs::path& yaml_path, const GridMap& map) {
  check_map(map, "write_map_server");
  if (!yaml_path.has_filename())
    throw std::invalid_argument("write_map_server: yaml_path must name a file");
  const std::string pgm_name = yaml_path.stem().string() + ".pgm";
  if (pgm_name == yaml_path.filename().string())
    throw std::invalid_argument("write_map_server: yaml_path must not end in .pgm");

  std::string pgm = "P5\n# stereowalk map (ROS map_saver layout)\n" + std::to_string(map.width) +
                    " " + std::to_string(map.height) + "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + map.occupancy.size());
  for (int y = 0; y < map.height; ++y) {
    // Image row 0 is the map's top: the highest y.
    const std::size_t row = header + static_cast<std::size_t>(map.height - 1 - y) *
                                         static_cast<std::size_t>(map.width);
    for (int x = 0; x < map.width; ++x)
      pgm[row + static_cast<std::size_t>(x)] = static_cast<char>(map_saver_value(map.at(x, y)));
  }
  const std::string yaml = "image: " + pgm_name + "\nresolution: " + number_text(map.resolution) +
                           "\norigin: [" + number_text(map.origin.x()) + ", " +
                           number_text(map.origin.y()) + ", 0.0]\nnegate: 0\noccupied_thresh: " +
                           number_text(kMapServerOccupiedThresh) +
                           "\nfree_thresh: " + number_text(kMapServerFreeThresh) + "\n";

  const fs::path dir = yaml_path.has_parent_path() ? yaml_path.parent_path() : fs::path(".");
  io::OutputSet files(dir);
  files.add(pgm_name, [&](const fs::path& tmp) { write_file(tmp, pgm); });
  files.add(yaml_path.filename().string(), [&](const fs::path& tmp) { write_file(tmp, yaml); });
  files.commit();
}

GridMap read_map_server(const fs::path& yaml_path) {
  if (!fs::exists(yaml_path)) throw io::IoError(yaml_path, "map YAML missing");
  const MapYaml yaml(yaml_path, read_file(yaml_path, "map YAML"));

  const fs::path image_name = yaml.text("image");
  const double resolution = yaml.number("resolution");
  if (!(resolution > 0)) throw yaml.bad("resolution", "must be positive");
  const std::array<double, 3> origin = yaml.triple("origin");
  if (origin[2] != 0.0)
    throw yaml.bad("origin", "a rotated map (yaw " + number_text(origin[2]) + ") is not supported");
  const double occupied_thresh = yaml.number("occupied_thresh");
  const double free_thresh = yaml.number("free_thresh");
  if (!(occupied_thresh >= 0 && occupied_thresh <= 1))
    throw yaml.bad("occupied_thresh", "must lie in [0, 1]");
  if (!(free_thresh >= 0 && free_thresh <= occupied_thresh))
    throw yaml.bad("free_thresh", "must lie in [0, occupied_thresh]");
  const bool negate = yaml.flag("negate", false);
  MapMode mode = MapMode::kTrinary;
  if (yaml.has("mode")) {
    const std::string& m = yaml.text("mode");
    if (m == "scale")
      mode = MapMode::kScale;
    else if (m == "raw")
      mode = MapMode::kRaw;
    else if (m != "trinary")
      throw yaml.bad("mode", "expected trinary, scale or raw: '" + m + "'");
  }

  const fs::path image_path =
      image_name.is_absolute() ? image_name : yaml_path.parent_path() / image_name;
  const GrayImage image = read_map_image(image_path);

  GridMap map(image.width, image.height, resolution);
  map.origin = {origin[0], origin[1]};
  for (int row = 0; row < image.height; ++row) {
    const int y = image.height - 1 - row;  // row 0 is the top: the highest y
    for (int x = 0; x < image.width; ++x) {
      const int v = image.pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(image.width) +
                                 static_cast<std::size_t>(x)];
      float value = kUnknown;
      if (mode == MapMode::kRaw) {
        if (v <= 100) value = static_cast<float>(v) / 100.0f;
      } else {
        const double p = negate ? v / 255.0 : (255 - v) / 255.0;
        if (p > occupied_thresh)
          value = 1.0f;
        else if (p < free_thresh)
          value = 0.0f;
        else if (mode == MapMode::kScale && occupied_thresh > free_thresh)
          // map_server: 1 + 98 * ratio, of 0..100
          value = static_cast<float>(
              (1.0 + 98.0 * (p - free_thresh) / (occupied_thresh - free_thresh)) / 100.0);
      }
      map.at(x, y) = value;
    }
  }
  return map;
}

}  // namespace stereowalk::mapping
