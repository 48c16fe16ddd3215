// SPDX-License-Identifier: Apache-2.0
// Writes the hardware view of hls_cpp's fixed-point formats, so that the RTL takes every number
// from fixed_point.hpp and none is written by hand:
//   stereo_fixed_point.vh   Verilog localparams (no include guard: `include it inside each module)
// Usage: gen_hw_tables OUT_DIR
#include <bit>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "stereowalk/hls/fixed_point.hpp"

namespace {

namespace hls = stereowalk::hls;

static_assert(hls::kMaxDisparities == 1 << std::bit_width(unsigned{hls::kMaxDisparities - 1}));
constexpr int kDispBits = std::bit_width(unsigned{hls::kMaxDisparities - 1});
static_assert(hls::kCostNone == (1u << hls::kCostBits) - 1);
static_assert(hls::kCensusBits == 48 && hls::kHammingBits == std::bit_width(unsigned{hls::kCensusBits}));

std::string fixed_point_vh() {
  std::ostringstream o;
  auto integer = [&o](const char* name, long long value, const char* what) {
    o << "// " << what << "\nlocalparam integer " << name << " = " << value << ";\n";
  };
  auto flag = [&o](const char* name, unsigned value) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "%02X", value);
    o << "localparam logic [7:0] " << name << " = 8'h" << hex << ";\n";
  };
  o << "// generated from hls_cpp/include/stereowalk/hls/fixed_point.hpp by gen_hw_tables,"
       " do not edit\n"
       "// localparams only and no include guard: `include this file inside every module that\n"
       "// needs it.\n"
       "// Every module uses some of these (a lint.vlt waiver does not reach an include):\n"
       "// verilator lint_off UNUSEDPARAM\n\n";
  integer("STEREO_MAX_DISPARITIES", hls::kMaxDisparities, "disparity units, 0 .. N-1");
  integer("STEREO_DISP_BITS", kDispBits, "bits of a whole disparity");
  integer("STEREO_SUBPIXEL_BITS", hls::kSubpixelBits, "disparity output in 2^-bits px");
  integer("STEREO_CENSUS_RADIUS", hls::kCensusRadius, "census window (2r+1) x (2r+1)");
  integer("STEREO_CENSUS_BITS", hls::kCensusBits, "census code bits (centre skipped)");
  integer("STEREO_HAMMING_BITS", hls::kHammingBits, "Hamming distance of two codes, 0 .. 48");
  integer("STEREO_COST_BITS", hls::kCostBits, "aggregated window cost");
  integer("STEREO_COST_NONE", hls::kCostNone, "cost of \"no candidate\" (all ones)");
  integer("STEREO_UNIQUENESS_SHIFT", hls::kUniquenessShift, "UNIQUENESS is in 2^-this");
  integer("STEREO_RELIABILITY_SHIFT", hls::kReliabilityShift, "reliability = margin >> this");
  integer("STEREO_RECT_GRID_SHIFT", hls::kRectGridShift, "rectifier: a grid node every 2^this px");
  integer("STEREO_RECT_COORD_FRAC_BITS", hls::kRectCoordFracBits,
          "rectifier: int16 source coordinates in 2^-this px");
  integer("STEREO_RECT_MAP_NODE_BYTES", hls::kRectMapNodeBytes,
          "map RAM: bytes per node (left sx, sy, right sx, sy; int16 LE)");
  integer("STEREO_RECT_MAP_ROW_NODES", hls::kRectMapRowNodes, "map RAM: node address stride a row");
  integer("STEREO_RECT_DEFAULT_BAND_ROWS", hls::kRectDefaultBandRows,
          "rectifier: line buffers per camera");
  o << "// output flags (hls::Flag)\n";
  flag("STEREO_FLAG_VALID", hls::kFlagValid);
  flag("STEREO_FLAG_LR_MISMATCH", hls::kFlagLrMismatch);
  flag("STEREO_FLAG_AMBIGUOUS", hls::kFlagAmbiguous);
  flag("STEREO_FLAG_BORDER", hls::kFlagBorder);
  flag("STEREO_FLAG_RANGE_EDGE", hls::kFlagRangeEdge);
  flag("STEREO_FLAG_TRUNCATED", hls::kFlagTruncated);
  o << "// verilator lint_on UNUSEDPARAM\n";
  return o.str();
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: gen_hw_tables OUT_DIR\n";
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    write_file(dir / "stereo_fixed_point.vh", fixed_point_vh());
  } catch (const std::exception& e) {
    std::cerr << "gen_hw_tables: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
