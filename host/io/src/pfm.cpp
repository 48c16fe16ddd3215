// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/io/pfm.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "stereowalk/io/io_error.hpp"

namespace stereowalk::io {

static_assert(std::endian::native == std::endian::little, "PFM I/O assumes a little-endian host");

Plane<float> read_pfm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  std::string magic;
  int width = 0;
  int height = 0;
  double scale = 0.0;
  in >> magic >> width >> height >> scale;
  if (!in || magic != "Pf") throw IoError(path, "not a grayscale PFM file (expected header 'Pf')");
  if (width <= 0 || height <= 0 || width > 65536 || height > 65536)
    throw IoError(path, "bad PFM size " + std::to_string(width) + "x" + std::to_string(height));
  if (scale == 0.0 || !std::isfinite(scale)) throw IoError(path, "bad PFM scale");
  in.get();  // the single whitespace byte after the header
  // The data must be there before the image is allocated: a 20-byte header can claim 16 GiB.
  const std::streampos data_start = in.tellg();
  in.seekg(0, std::ios::end);
  const auto available = static_cast<std::uint64_t>(in.tellg() - data_start);
  in.seekg(data_start);
  if (available < 4ULL * static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height))
    throw IoError(path, "truncated PFM data (" + std::to_string(width) + "x" +
                            std::to_string(height) + " needs " +
                            std::to_string(4ULL * static_cast<std::uint64_t>(width) * height) +
                            " bytes)");
  const bool big_endian = scale > 0.0;
  Plane<float> image(width, height);
  std::vector<char> bytes(static_cast<std::size_t>(width) * 4);
  for (int y = height - 1; y >= 0; --y) {
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!in) throw IoError(path, "truncated PFM data");
    float* dst = image.row(y);
    for (int x = 0; x < width; ++x) {
      std::uint32_t word = 0;
      std::memcpy(&word, bytes.data() + 4 * x, 4);
      if (big_endian) word = __builtin_bswap32(word);
      dst[x] = std::bit_cast<float>(word);
    }
  }
  return image;
}

void write_pfm(const std::filesystem::path& path, const Plane<float>& image) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw IoError(path, "cannot open for writing");
  out << "Pf\n" << image.width() << ' ' << image.height() << "\n-1\n";
  for (int y = image.height() - 1; y >= 0; --y)
    out.write(reinterpret_cast<const char*>(image.row(y)),
              static_cast<std::streamsize>(sizeof(float) * static_cast<std::size_t>(image.width())));
  out.close();
  if (!out) throw IoError(path, "write failed");
}

}  // namespace stereowalk::io
