// SPDX-License-Identifier: Apache-2.0
#include "engine_config.hpp"

#include <cctype>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"

namespace stereowalk::cli {

namespace {

std::string lower(std::string_view name) {
  std::string out(name);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

EngineConfig load_engine_config(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open config file");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string() + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object()) throw InputError(path.string() + ": expected a JSON object of parameters");
  EngineConfig config;
  auto& p = config.params;
  std::string known;
  for (const auto& f : hls::kEngineParamFields)
    known += lower(f.info->name) + ", ";
  known += "window";
  for (const auto& [key, value] : doc.items()) {
    const std::string where = path.string() + ": \"" + key + "\"";
    if (!value.is_number_integer())
      throw InputError(where + " must be an integer, not " + value.dump());
    const auto v = value.get<long long>();
    if (key == "window") {
      if (!hls::is_supported_window(static_cast<int>(v)))
        throw InputError(where + " = " + std::to_string(v) + ": the window must be 5, 7, 9 or 11");
      config.window = static_cast<int>(v);
      continue;
    }
    std::uint8_t* target = nullptr;
    const regmap::FieldInfo* info = nullptr;
    for (const auto& f : hls::kEngineParamFields)
      if (key == lower(f.info->name)) {
        target = &(p.*f.member);
        info = f.info;
      }
    if (target == nullptr)
      throw InputError(where + " is not a stereo parameter (known: " + known + ")");
    if (v < info->min || v > info->max)
      throw InputError(where + " = " + std::to_string(v) + " is outside its range " +
                       std::to_string(info->min) + ".." + std::to_string(info->max));
    *target = static_cast<std::uint8_t>(v);
  }
  return config;
}

SearchedRange searched_range(const hls::EngineParams& params) {
  return {params.first_disparity(), params.last_disparity()};
}

}  // namespace stereowalk::cli
