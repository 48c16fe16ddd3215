// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/io/ply.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "stereowalk/io/io_error.hpp"

namespace stereowalk::io {

static_assert(std::endian::native == std::endian::little, "PLY I/O assumes a little-endian host");

namespace {
constexpr const char* kProperties[] = {"float x", "float y", "float z", "uchar red",
                                       "uchar green", "uchar blue"};
constexpr std::size_t kVertexBytes = 3 * sizeof(float) + 3;
}  // namespace

void write_ply(const std::filesystem::path& path, std::span<const PlyPoint> points) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw IoError(path, "cannot open for writing");
  out << "ply\nformat binary_little_endian 1.0\ncomment stereowalk\nelement vertex "
      << points.size() << "\n";
  for (const char* p : kProperties) out << "property " << p << "\n";
  out << "end_header\n";
  std::vector<char> buffer(points.size() * kVertexBytes);
  char* dst = buffer.data();
  for (const PlyPoint& p : points) {
    std::memcpy(dst, p.position.data(), 3 * sizeof(float));
    dst[12] = static_cast<char>(p.colour.r);
    dst[13] = static_cast<char>(p.colour.g);
    dst[14] = static_cast<char>(p.colour.b);
    dst += kVertexBytes;
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  if (!out) throw IoError(path, "write failed");
}

std::vector<PlyPoint> read_ply(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  std::string line;
  if (!std::getline(in, line) || line != "ply") throw IoError(path, "not a PLY file");
  bool binary = false, ascii = false;
  std::size_t count = 0;
  std::vector<std::string> properties;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      std::string format;
      words >> format;
      binary = format == "binary_little_endian";
      ascii = format == "ascii";
    } else if (keyword == "element") {
      std::string name;
      words >> name >> count;
      if (name != "vertex") throw IoError(path, "only a vertex element is supported");
    } else if (keyword == "property") {
      std::string rest;
      std::getline(words >> std::ws, rest);
      properties.push_back(rest);
    }
  }
  if (!in) throw IoError(path, "no end_header");
  if (!binary && !ascii) throw IoError(path, "unsupported PLY format");
  if (properties != std::vector<std::string>(std::begin(kProperties), std::end(kProperties)))
    throw IoError(path, "expected the properties x, y, z (float) and red, green, blue (uchar)");
  if (count > (std::size_t{1} << 28)) throw IoError(path, "implausible vertex count");
  std::vector<PlyPoint> points(count);
  for (PlyPoint& p : points) {
    if (binary) {
      char bytes[kVertexBytes];
      if (!in.read(bytes, kVertexBytes)) throw IoError(path, "truncated vertex data");
      std::memcpy(p.position.data(), bytes, 3 * sizeof(float));
      p.colour = {static_cast<std::uint8_t>(bytes[12]), static_cast<std::uint8_t>(bytes[13]),
                  static_cast<std::uint8_t>(bytes[14])};
    } else {
      int r = 0, g = 0, b = 0;
      if (!(in >> p.position[0] >> p.position[1] >> p.position[2] >> r >> g >> b))
        throw IoError(path, "truncated vertex data");
      for (const int c : {r, g, b})
        if (c < 0 || c > 255) throw IoError(path, "colour " + std::to_string(c) + " out of 0..255");
      p.colour = {static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                  static_cast<std::uint8_t>(b)};
    }
  }
  return points;
}

}  // namespace stereowalk::io
