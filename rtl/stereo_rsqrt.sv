// hls::rsqrt in hardware: a window variance v (unsigned) in the table's floating format,
// 1/sqrt(v) ~= mantissa * 2^-(STEREO_RSQRT_LUT_FRAC_BITS + exponent).
//   b = bit_width(v), j = floor((b - (STEREO_RSQRT_INDEX_BITS - 1)) / 2),
//   vn = v >> 2j (j >= 0) or v << -2j (j < 0), mantissa = LUT[vn]; v = 0 gives mantissa 0.
//
// Latency 2, one variance per clock: stage 1 normalizes and registers the table address, stage
// 2 is the table's synchronous read. side_i (SideBits of anything) travels alongside and leaves
// with its result, so that a user keeps its own data aligned without counting stages.
module stereo_rsqrt (
  clk_i,
  rst_ni,
  flush_i,
  valid_i,
  variance_i,
  side_i,
  valid_o,
  mantissa_o,
  exponent_o,
  side_o
);
`include "stereo_fixed_point.vh"
  parameter LutFile = "stereo_rsqrt_lut.memh";
  parameter integer SideBits = 1;
  localparam integer AddrBits = $clog2(STEREO_RSQRT_LUT_DEPTH);
  localparam integer CountBits = $clog2(STEREO_VARIANCE_BITS + 1);
  localparam integer IndexMsb = STEREO_RSQRT_INDEX_BITS - 1;

  input  logic                                     clk_i;
  input  logic                                     rst_ni;
  input  logic                                     flush_i;
  input  logic                                     valid_i;
  input  logic        [STEREO_VARIANCE_BITS-1:0]   variance_i;
  input  logic        [SideBits-1:0]               side_i;
  output logic                                     valid_o;
  output logic        [STEREO_RSQRT_LUT_WIDTH-1:0] mantissa_o;
  output logic signed [STEREO_RSQRT_EXP_BITS-1:0]  exponent_o;
  output logic        [SideBits-1:0]               side_o;

  // ---- Stage 1: bit width, exponent, normalized index --------------------------------------
  logic        [CountBits-1:0]             width_d;
  logic signed [STEREO_RSQRT_EXP_BITS-1:0] exp_d;
  logic        [IndexMsb:0]                vn_d;
  logic        [AddrBits-1:0]              addr_d;
  integer                                  j;

  always_comb begin
    width_d = '0;
    for (int i = 0; i < STEREO_VARIANCE_BITS; i++) begin
      if (variance_i[i]) width_d = CountBits'(i + 1);
    end
  end

  always_comb begin
    j = {{(32 - CountBits){1'b0}}, width_d};
    j = (j - IndexMsb) >>> 1;
    exp_d = STEREO_RSQRT_EXP_BITS'(j);
    vn_d = '0;
    if (j >= 0) begin
      vn_d = STEREO_RSQRT_INDEX_BITS'(variance_i >> (2 * j));
    end else begin
      vn_d = STEREO_RSQRT_INDEX_BITS'(variance_i << (-2 * j));
    end
    // 2^(INDEX_BITS-2) <= vn < 2^INDEX_BITS for v > 0; v = 0 reads any entry, masked below.
    addr_d = AddrBits'(vn_d - STEREO_RSQRT_INDEX_BITS'(STEREO_RSQRT_INDEX_MIN));
  end

  logic                                    valid1_q;
  logic                                    zero1_q;
  logic signed [STEREO_RSQRT_EXP_BITS-1:0] exp1_q;
  logic        [AddrBits-1:0]              addr1_q;
  logic        [SideBits-1:0]              side1_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid1_q <= 1'b0;
      zero1_q  <= 1'b0;
      exp1_q   <= '0;
      addr1_q  <= '0;
      side1_q  <= '0;
    end else begin
      valid1_q <= valid_i && !flush_i;
      zero1_q  <= variance_i == '0;
      exp1_q   <= exp_d;
      addr1_q  <= addr_d;
      side1_q  <= side_i;
    end
  end

  // ---- Stage 2: table read -----------------------------------------------------------------
  logic [STEREO_RSQRT_LUT_WIDTH-1:0] lut_data;

  stereo_rsqrt_rom #(
    .LutFile(LutFile)
  ) u_rom (
    .clk_i (clk_i),
    .addr_i(addr1_q),
    .data_o(lut_data)
  );

  logic                                    valid2_q;
  logic                                    zero2_q;
  logic signed [STEREO_RSQRT_EXP_BITS-1:0] exp2_q;
  logic        [SideBits-1:0]              side2_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid2_q <= 1'b0;
      zero2_q  <= 1'b0;
      exp2_q   <= '0;
      side2_q  <= '0;
    end else begin
      valid2_q <= valid1_q && !flush_i;
      zero2_q  <= zero1_q;
      exp2_q   <= exp1_q;
      side2_q  <= side1_q;
    end
  end

  assign valid_o    = valid2_q;
  assign mantissa_o = zero2_q ? '0 : lut_data;
  assign exponent_o = zero2_q ? '0 : exp2_q;
  assign side_o     = side2_q;
endmodule
