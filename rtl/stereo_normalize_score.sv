// hls::normalized_score, combinational: a unit score in Q1.STEREO_SCORE_FRAC_BITS NCC with the
// left window's reciprocal square root,
//   c = clamp(floor(score * mantissa / 2^(exponent + STEREO_NORM_SHIFT)), -1.0, +1.0).
// One signed 32 x unsigned 16 multiplier, an arithmetic shift and a clamp.
module stereo_normalize_score (
  score_i,
  mantissa_i,
  exponent_i,
  ncc_o
);
`include "stereo_fixed_point.vh"
  localparam integer NccBits = STEREO_SCORE_FRAC_BITS + 2;  // -1.0 .. +1.0 inclusive
  localparam integer ProdBits = STEREO_SCORE_BITS + STEREO_RSQRT_LUT_WIDTH + 1;

  input  logic signed [STEREO_SCORE_BITS-1:0]     score_i;
  input  logic        [STEREO_RSQRT_LUT_WIDTH-1:0] mantissa_i;
  input  logic signed [STEREO_RSQRT_EXP_BITS-1:0] exponent_i;
  output logic signed [NccBits-1:0]               ncc_o;

  // Yosys 0.23 does not sign-extend size casts of signed values: extensions are written out.
  localparam logic signed [ProdBits-1:0] One = ProdBits'(STEREO_SCORE_ONE);
  localparam logic signed [ProdBits-1:0] MinusOne = -One;

  logic signed [ProdBits-1:0] score_x;
  logic signed [ProdBits-1:0] mantissa_x;
  logic signed [ProdBits-1:0] prod;
  logic signed [ProdBits-1:0] shifted;
  integer                     shift;

  always_comb begin
    score_x = {{(ProdBits - STEREO_SCORE_BITS){score_i[STEREO_SCORE_BITS-1]}}, score_i};
    mantissa_x = {{(ProdBits - STEREO_RSQRT_LUT_WIDTH){1'b0}}, mantissa_i};
    prod = score_x * mantissa_x;
    shift = {{(32 - STEREO_RSQRT_EXP_BITS){exponent_i[STEREO_RSQRT_EXP_BITS-1]}}, exponent_i};
    shift = shift + STEREO_NORM_SHIFT;
    shifted = prod >>> shift;
    ncc_o = shifted[NccBits-1:0];
    if (shifted > One) begin
      ncc_o = One[NccBits-1:0];
    end else if (shifted < MinusOne) begin
      ncc_o = MinusOne[NccBits-1:0];
    end
  end
endmodule
