// Writes the hardware view of hls_cpp's fixed-point formats, so that the RTL takes every number
// from fixed_point.hpp and none is written by hand:
//   stereo_fixed_point.vh   Verilog localparams (no include guard: `include it inside each module)
//   stereo_rsqrt_lut.memh   kRsqrtLut, one 16-bit hex word per line for vn = 1024 .. 4095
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

// Window variances (window_variance format) are below 2^30 for every supported window.
constexpr int kVarianceBits = 30;
// normalized_score's shift is exponent + kNormShift: LUT fraction + score shift - Q1.14 fraction.
constexpr int kNormShift = hls::kRsqrtLutFracBits + hls::kScoreShift - hls::kScoreFracBits;
static_assert(hls::normalized_score(1 << kNormShift, hls::Rsqrt{1, 0}) == 1);
static_assert(hls::normalized_score((1 << kNormShift) - 1, hls::Rsqrt{1, 0}) == 0);
constexpr int kRsqrtExpMin = hls::rsqrt(1).exponent;
constexpr int kRsqrtExpMax = hls::rsqrt((1u << kVarianceBits) - 1).exponent;
static_assert(hls::kMaxDisparities == 1 << std::bit_width(unsigned{hls::kMaxDisparities - 1}));
// Bits of a two's complement integer holding lo .. hi.
constexpr int signed_bits(int lo, int hi) {
  int n = 1;
  while (lo < -(1 << (n - 1)) || hi > (1 << (n - 1)) - 1) ++n;
  return n;
}
constexpr int kRsqrtExpBits = signed_bits(kRsqrtExpMin, kRsqrtExpMax);
constexpr int kDispBits = std::bit_width(unsigned{hls::kMaxDisparities - 1});
constexpr int kLutWidth = std::bit_width(hls::kRsqrtLutMax);
constexpr std::uint32_t kLutDepth = hls::kRsqrtIndexEnd - hls::kRsqrtIndexMin;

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
  integer("STEREO_SCORE_FRAC_BITS", hls::kScoreFracBits, "NCC scores in Q1.frac");
  integer("STEREO_SCORE_ONE", hls::kScoreOne, "NCC 1.0");
  integer("STEREO_THRESHOLD_SHIFT", hls::kThresholdShift, "8-bit register to Q1.frac shift");
  integer("STEREO_SCORE_SHIFT", hls::kScoreShift, "unit score = cov * m >> this");
  integer("STEREO_SCORE_BITS", 32, "unit scores: signed, most negative = no peak");
  o << "// no candidate / no peak (kNoPeak)\nlocalparam logic signed [31:0] STEREO_NO_PEAK = "
       "32'sh"
    << std::hex << std::uppercase << static_cast<std::uint32_t>(hls::kNoPeak) << std::dec
    << ";\n";
  integer("STEREO_VARIANCE_BITS", kVarianceBits, "window variances, unsigned");
  integer("STEREO_RSQRT_INDEX_BITS", hls::kRsqrtIndexBits, "normalized variance vn bits");
  integer("STEREO_RSQRT_INDEX_MIN", hls::kRsqrtIndexMin, "first table index (vn)");
  integer("STEREO_RSQRT_INDEX_END", hls::kRsqrtIndexEnd, "one past the last table index");
  integer("STEREO_RSQRT_LUT_DEPTH", kLutDepth, "table entries");
  integer("STEREO_RSQRT_LUT_WIDTH", kLutWidth, "table entry (mantissa) bits");
  integer("STEREO_RSQRT_LUT_FRAC_BITS", hls::kRsqrtLutFracBits, "1/sqrt(v) ~ m * 2^-(this + j)");
  integer("STEREO_RSQRT_EXP_MIN", kRsqrtExpMin, "smallest exponent j (v = 1)");
  integer("STEREO_RSQRT_EXP_MAX", kRsqrtExpMax, "largest exponent j (v = 2^bits - 1)");
  integer("STEREO_RSQRT_EXP_BITS", kRsqrtExpBits, "signed bits of the exponent");
  integer("STEREO_NORM_SHIFT", kNormShift, "normalized_score shift = exponent + this");
  integer("STEREO_TEXTURE_REL_SHIFT", hls::kTextureReliabilityShift, "texture reliability");
  integer("STEREO_AMBIGUITY_REL_SHIFT", hls::kAmbiguityReliabilityShift, "ambiguity reliability");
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
  flag("STEREO_FLAG_LOW_TEXTURE", hls::kFlagLowTexture);
  flag("STEREO_FLAG_AMBIGUOUS", hls::kFlagAmbiguous);
  flag("STEREO_FLAG_BORDER", hls::kFlagBorder);
  flag("STEREO_FLAG_RANGE_EDGE", hls::kFlagRangeEdge);
  flag("STEREO_FLAG_LOW_SCORE", hls::kFlagLowScore);
  flag("STEREO_FLAG_TRUNCATED", hls::kFlagTruncated);
  o << "// verilator lint_on UNUSEDPARAM\n";
  return o.str();
}

std::string rsqrt_memh() {
  std::ostringstream o;
  for (std::uint32_t vn = hls::kRsqrtIndexMin; vn < hls::kRsqrtIndexEnd; ++vn) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "%04x", static_cast<unsigned>(hls::kRsqrtLut[vn]));
    o << hex << '\n';
  }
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
    write_file(dir / "stereo_rsqrt_lut.memh", rsqrt_memh());
  } catch (const std::exception& e) {
    std::cerr << "gen_hw_tables: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
