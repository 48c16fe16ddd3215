// SPDX-License-Identifier: Apache-2.0
#include "link_script.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "stereowalk/link/link_protocol.h"
#include "stereowalk/regmap/camera_regs.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"

namespace stereowalk::cli {
namespace {

namespace rm = regmap;
namespace cam = regmap::camera;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}
std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
  return s;
}

// 0..max, decimal or 0x hex; nullopt otherwise.
std::optional<long> parse_number(const std::string& s, long max) {
  try {
    // Decimal, or hexadecimal after 0x (not C's octal: "010" is ten).
    const bool hex = s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
    const std::string digits = hex ? s.substr(2) : s;
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [&](unsigned char c) {
          return hex ? std::isxdigit(c) != 0 : std::isdigit(c) != 0;
        }))
      return std::nullopt;
    std::size_t used = 0;
    const long v = std::stol(digits, &used, hex ? 16 : 10);
    if (used != digits.size() || v < 0 || v > max) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<std::vector<std::uint8_t>> parse_hex(const std::vector<std::string>& args,
                                                   std::size_t from) {
  std::string digits;
  for (std::size_t i = from; i < args.size(); ++i) digits += args[i];
  if (digits.size() % 2 != 0) return std::nullopt;
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i < digits.size(); i += 2) {
    if (!std::isxdigit(static_cast<unsigned char>(digits[i])) ||
        !std::isxdigit(static_cast<unsigned char>(digits[i + 1])))
      return std::nullopt;
    out.push_back(static_cast<std::uint8_t>(std::stoul(digits.substr(i, 2), nullptr, 16)));
  }
  return out;
}

// A register (by name) or a field (by its find_field key) of the engine's map.
struct Target {
  std::uint8_t address = 0, mask = 0xFF, lsb = 0;
  bool is_field = false;
};
std::optional<Target> engine_target(const std::string& name) {
  for (const auto& r : rm::kRegisters)
    if (r.name == upper(name)) return Target{r.address, 0xFF, 0, false};
  if (const rm::FieldInfo* f = rm::find_field(lower(name)))
    return Target{f->address, f->mask(), f->lsb, true};
  return std::nullopt;
}
std::optional<std::uint8_t> camera_register(const std::string& name) {
  for (const auto& r : cam::kRegisters)
    if (r.name == upper(name)) return r.address;
  return std::nullopt;
}
const char* kSensorNames[] = {"left", "right"};

}  // namespace

std::vector<ScriptCommand> load_link_script(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("link script " + path.string() + ": cannot be read");
  std::vector<ScriptCommand> script;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const std::string where = path.string() + ":" + std::to_string(line) + ": ";
    std::string body = text.substr(0, text.find('#'));
    std::istringstream words(body);
    ScriptCommand c;
    c.line = line;
    if (!(words >> c.verb)) continue;
    c.verb = lower(c.verb);
    for (std::string w; words >> w;) c.args.push_back(w);
    c.text = c.verb;
    for (const auto& a : c.args) c.text += " " + a;
    auto fail = [&](const std::string& what) { throw InputError(where + what + " in '" + c.text + "'"); };
    auto want_args = [&](std::size_t lo, std::size_t hi) {
      if (c.args.size() < lo || c.args.size() > hi) fail("wrong number of arguments");
    };
    if (c.verb == "write" || c.verb == "read") {
      want_args(c.verb == "write" ? 2 : 1, c.verb == "write" ? 2 : 1);
      const auto t = engine_target(c.args[0]);
      if (!t) fail("no engine register or field '" + c.args[0] + "' (see docs/registers.md)");
      c.address = t->address;
      c.field_mask = t->mask;
      c.field_lsb = t->lsb;
      c.is_field = t->is_field;
      if (c.verb == "write") {
        const long max = c.is_field ? (c.field_mask >> c.field_lsb) : 255;
        const auto v = parse_number(c.args[1], max);
        if (!v) fail("value '" + c.args[1] + "' is not a number 0.." + std::to_string(max));
        c.value = static_cast<std::uint8_t>(*v);
      }
    } else if (c.verb == "commit") {
      if (c.args.empty() || c.args.size() > LINK_COMMIT_PAIRS_MAX) fail("1 to 16 NAME=VALUE pairs");
      for (const auto& a : c.args) {
        const auto eq = a.find('=');
        if (eq == std::string::npos) fail("'" + a + "' is not NAME=VALUE");
        const auto t = engine_target(a.substr(0, eq));
        if (!t || t->is_field) fail("no engine register '" + a.substr(0, eq) + "'");
        const auto v = parse_number(a.substr(eq + 1), 255);
        if (!v) fail("value '" + a.substr(eq + 1) + "' is not a number 0..255");
        c.set.emplace_back(t->address, static_cast<std::uint8_t>(*v));
      }
    } else if (c.verb == "camera") {
      std::vector<std::string> a = c.args;
      c.sensors = {0, 1};
      if (!a.empty() && (lower(a[0]) == "left" || lower(a[0]) == "right" || lower(a[0]) == "both")) {
        if (lower(a[0]) == "left") c.sensors = {0};
        if (lower(a[0]) == "right") c.sensors = {1};
        a.erase(a.begin());
      }
      if (a.size() != 2) fail("camera [left|right|both] NAME VALUE");
      const auto reg = camera_register(a[0]);
      if (!reg) fail("no camera register '" + a[0] + "' (see docs/camera-registers.md)");
      const auto v = parse_number(a[1], 255);
      if (!v) fail("value '" + a[1] + "' is not a number 0..255");
      c.address = *reg;
      c.value = static_cast<std::uint8_t>(*v);
    } else if (c.verb == "status" || c.verb == "version") {
      want_args(0, 0);
    } else if (c.verb == "ping" || c.verb == "raw") {
      if (c.verb == "raw" && c.args.empty()) fail("raw needs bytes");
      const auto bytes = parse_hex(c.args, 0);
      if (!bytes) fail("bytes must be hexadecimal pairs");
      if (c.verb == "ping" && bytes->size() > LINK_PAYLOAD_MAX) fail("at most 32 bytes");
      c.bytes = *bytes;
    } else if (c.verb == "sleep" || c.verb == "wait-frames") {
      want_args(1, 1);
      const auto v = parse_number(c.args[0], 1000000);
      if (!v) fail("'" + c.args[0] + "' is not a number 0..1000000");
      c.number = *v;
    } else {
      fail("unknown command '" + c.verb +
           "' (write, read, commit, camera, status, version, ping, raw, sleep, wait-frames)");
    }
    script.push_back(std::move(c));
  }
  return script;
}

ScriptResult run_link_script(const std::vector<ScriptCommand>& script, link::LinkClient& client,
                             ScriptHost& host, bool print) {
  ScriptResult result;
  for (const ScriptCommand& c : script) {
    nlohmann::json r = {{"line", c.line}, {"command", c.text}};
    std::string shown;
    try {
      if (c.verb == "write") {
        std::uint8_t v = c.value;
        if (c.is_field) {
          const std::uint8_t old = client.read_register(c.address);
          v = static_cast<std::uint8_t>((old & ~c.field_mask) | ((c.value << c.field_lsb) & c.field_mask));
        }
        client.write_register(c.address, v);
        r["status"] = "OK";
      } else if (c.verb == "read") {
        const std::uint8_t raw = client.read_register(c.address);
        const int v = (raw & c.field_mask) >> c.field_lsb;
        r["status"] = "OK";
        r["value"] = v;
        shown = " " + std::to_string(v);
      } else if (c.verb == "commit") {
        const std::uint16_t frame = client.commit(c.set);
        r["status"] = "OK";
        r["frame_count"] = frame;
        shown = " at frame count " + std::to_string(frame);
      } else if (c.verb == "camera") {
        for (const int s : c.sensors) client.write_camera(static_cast<std::uint8_t>(s), c.address, c.value);
        r["status"] = "OK";
      } else if (c.verb == "status") {
        const link::LinkStatus s = client.status();
        r["status"] = "OK";
        r["engine_status"] = s.engine_status;
        r["frame_count"] = s.frame_count;
        r["counters"] = {{"packets", s.packets}, {"crc_errors", s.crc_errors},
                         {"framing_errors", s.framing_errors}, {"overruns", s.overruns},
                         {"nacks", s.nacks}, {"retries", s.retries}};
        shown = " engine status 0x" + std::string(1, "0123456789abcdef"[s.engine_status >> 4]) +
                "0123456789abcdef"[s.engine_status & 15] + ", frame count " +
                std::to_string(s.frame_count) + ", packets " + std::to_string(s.packets) +
                ", CRC errors " + std::to_string(s.crc_errors) + ", framing errors " +
                std::to_string(s.framing_errors) + ", NACKs " + std::to_string(s.nacks);
      } else if (c.verb == "version") {
        const link::VersionInfo v = client.version();
        r["status"] = "OK";
        r["version"] = {{"protocol", v.protocol}, {"firmware", std::to_string(v.firmware_major) + "." + std::to_string(v.firmware_minor)},
                        {"engine_id", v.engine_id}, {"engine_version", v.engine_version}};
        shown = " protocol " + std::to_string(v.protocol) + ", firmware " +
                std::to_string(v.firmware_major) + "." + std::to_string(v.firmware_minor) +
                ", engine id " + std::to_string(v.engine_id) + " version " +
                std::to_string(v.engine_version);
      } else if (c.verb == "ping") {
        const auto echo = client.ping(c.bytes);
        r["status"] = echo == c.bytes ? "OK" : "WRONG_ECHO";
        if (echo != c.bytes) ++result.refused;
      } else if (c.verb == "raw") {
        const auto replies = client.send_raw(c.bytes, std::chrono::milliseconds(20));
        nlohmann::json frames = nlohmann::json::array();
        for (const auto& rep : replies) {
          nlohmann::json f = {{"decoded", rep.decoded}, {"crc_ok", rep.crc_ok}};
          std::string hex;
          for (const std::uint8_t b : rep.frame) {
            char h[4];
            std::snprintf(h, sizeof h, "%02x", b);
            hex += h;
          }
          f["bytes"] = hex;
          if (rep.crc_ok && rep.frame.size() >= LINK_RESPONSE_HEADER + LINK_CRC_BYTES)
            f["status"] = link::status_name(rep.frame[LINK_OFFSET_STATUS]);
          shown += " [" + hex + (f.contains("status") ? " " + f["status"].get<std::string>() : std::string(rep.decoded ? " bad CRC" : " undecodable")) + "]";
          frames.push_back(f);
        }
        if (replies.empty()) shown = " no response";
        r["status"] = "SENT";
        r["replies"] = frames;
      } else if (c.verb == "sleep") {
        host.sleep_ms(c.number);
        r["status"] = "OK";
      } else if (c.verb == "wait-frames") {
        host.wait_frames(c.number);
        r["status"] = "OK";
      }
    } catch (const link::LinkNack& e) {
      r["status"] = link::status_name(e.status());
      r["error"] = e.what();
      ++result.refused;
    } catch (const link::LinkTimeout& e) {
      r["status"] = "TIMEOUT";
      r["error"] = e.what();
      ++result.refused;
    }
    if (print) {
      const std::string st = r["status"].get<std::string>();
      std::printf("link: %d: %s -> %s%s\n", c.line, c.text.c_str(),
                  st == "OK" || st == "SENT" ? st.c_str() : ("NACK " + st).c_str(),
                  shown.c_str());
    }
    result.responses.push_back(r);
  }
  return result;
}

nlohmann::json dump_registers(link::LinkClient& client, bool print) {
  nlohmann::json j;
  const auto values = client.read_block(0, static_cast<std::uint8_t>(rm::kRegisters.size()));
  nlohmann::json fpga = nlohmann::json::object();
  for (std::size_t i = 0; i < rm::kRegisters.size(); ++i) {
    const auto& r = rm::kRegisters[i];
    fpga[std::string(r.name)] = values[r.address];
    if (print) std::printf("fpga   %-16s 0x%02x %3u\n", std::string(r.name).c_str(), values[r.address], values[r.address]);
  }
  j["fpga"] = fpga;
  nlohmann::json cameras = nlohmann::json::object();
  for (int s = 0; s < 2; ++s) {
    nlohmann::json regs = nlohmann::json::object();
    for (const auto& r : cam::kRegisters) {
      try {
        const std::uint8_t v = client.read_camera(static_cast<std::uint8_t>(s), r.address);
        regs[std::string(r.name)] = v;
        if (print)
          std::printf("camera %-5s %-10s 0x%02x %3u\n", kSensorNames[s], std::string(r.name).c_str(), v, v);
      } catch (const link::LinkNack& e) {
        regs[std::string(r.name)] = link::status_name(e.status());
        if (print) std::printf("camera %-5s %-10s %s\n", kSensorNames[s], std::string(r.name).c_str(), e.what());
      }
    }
    cameras[kSensorNames[s]] = regs;
  }
  j["cameras"] = cameras;
  return j;
}

}  // namespace stereowalk::cli
