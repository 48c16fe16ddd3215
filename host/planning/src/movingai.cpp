// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/planning/movingai.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "stereowalk/io/io_error.hpp"

namespace stereowalk::planning {

mapping::GridMap read_movingai_map(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw io::IoError(path, "cannot open for reading");
  std::string key, type;
  int width = -1, height = -1;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    words >> key;
    if (key == "type") words >> type;
    else if (key == "height") words >> height;
    else if (key == "width") words >> width;
    else if (key == "map") break;
    else if (!key.empty()) throw io::IoError(path, "unexpected header line '" + line + "'");
    key.clear();
  }
  if (type != "octile") throw io::IoError(path, "not a MovingAI octile map (type '" + type + "')");
  if (width <= 0 || height <= 0 || width > 1 << 13 || height > 1 << 13)
    throw io::IoError(path, "bad map size " + std::to_string(width) + "x" + std::to_string(height));
  mapping::GridMap map(width, height, 1.0, 1.0f);
  for (int y = 0; y < height; ++y) {
    if (!std::getline(in, line))
      throw io::IoError(path, "map has fewer than " + std::to_string(height) + " rows");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (static_cast<int>(line.size()) != width)
      throw io::IoError(path, "row " + std::to_string(y) + " has " + std::to_string(line.size()) +
                                  " cells, not " + std::to_string(width));
    for (int x = 0; x < width; ++x) {
      const char c = line[static_cast<std::size_t>(x)];
      if (c == '.' || c == 'G' || c == 'S') map.at(x, y) = 0.0f;
      else if (c == '@' || c == 'O' || c == 'T' || c == 'W') map.at(x, y) = 1.0f;
      else
        throw io::IoError(path, std::string("unknown terrain '") + c + "' in row " +
                                    std::to_string(y));
    }
  }
  return map;
}

std::vector<ScenarioProblem> read_movingai_scen(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw io::IoError(path, "cannot open for reading");
  std::string line;
  if (!std::getline(in, line) || line.rfind("version", 0) != 0)
    throw io::IoError(path, "not a MovingAI scenario (no 'version' line)");
  std::vector<ScenarioProblem> problems;
  for (int number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::istringstream fields(line);
    ScenarioProblem p;
    std::string length;
    if (!(fields >> p.bucket >> p.map >> p.map_width >> p.map_height >> p.start.x() >>
          p.start.y() >> p.goal.x() >> p.goal.y() >> length))
      throw io::IoError(path, "line " + std::to_string(number) + ": expected 9 fields");
    try {
      std::size_t used = 0;
      p.optimal_length = std::stod(length, &used);
      if (used != length.size() || !std::isfinite(p.optimal_length) || p.optimal_length < 0)
        throw std::invalid_argument(length);
    } catch (const std::exception&) {
      throw io::IoError(path, "line " + std::to_string(number) + ": bad length '" + length + "'");
    }
    const auto dot = length.find('.');
    const int decimals = dot == std::string::npos ? 0 : static_cast<int>(length.size() - dot - 1);
    p.printed_precision = std::pow(10.0, -decimals);
    problems.push_back(p);
  }
  return problems;
}

}  // namespace stereowalk::planning
