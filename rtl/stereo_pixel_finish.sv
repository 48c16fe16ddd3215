// hls::finish_pixel in hardware: from one pixel's peak search results to its disparity
// (1/2^STEREO_SUBPIXEL_BITS px), reliability and flags, bit for bit as the model.
//
// One pixel per clock, latency 5 (valid_o follows valid_i by five rising edges):
//   1-2  left window rsqrt (stereo_rsqrt); the border, texture, truncation and range-edge
//        decisions travel alongside as side data
//   3    the four normalized_score multiplies with saturation (NCC in Q1.14)
//   4    equiangular sub-pixel offset (comparators of 16|num| against (2k-1) den), curvature,
//        margin, texture and ambiguity reliability terms, AMBIGUOUS / LOW_SCORE
//   5    reliability = min of the terms, flag byte, VALID
// Scores are unit scores (signed); STEREO_NO_PEAK marks "no peak" (second_i only, in practice).
// The peak search guarantees best >= best_minus, best >= best_plus, second <= best; the
// sub-pixel comparators rely on it (|num| <= den), as does the hardware that feeds this block.
// Parameters are the frame's shadowed registers; texture_var_min_i is N^2 * TEXTURE_MIN^2.
// user_i (UserBits of anything) leaves with its pixel on user_o; flush_i drops the pixels in
// flight (synchronous; the engine's datapath clear).
module stereo_pixel_finish (
  clk_i,
  rst_ni,
  flush_i,
  valid_i,
  user_i,
  best_i,
  best_minus_i,
  best_plus_i,
  second_i,
  best_d_i,
  last_d_i,
  variance_l_i,
  texture_var_min_i,
  disp_min_i,
  disp_max_i,
  score_min_i,
  ambiguity_min_i,
  reliability_min_i,
  valid_o,
  disparity16_o,
  reliability_o,
  flags_o,
  user_o
);
`include "stereo_fixed_point.vh"
  parameter LutFile = "stereo_rsqrt_lut.memh";
  parameter integer UserBits = 1;
  localparam integer SB = STEREO_SCORE_BITS;
  localparam integer DB = STEREO_DISP_BITS;
  localparam integer VB = STEREO_VARIANCE_BITS;
  localparam integer OutBits = STEREO_DISP_BITS + STEREO_SUBPIXEL_BITS;
  localparam integer NccBits = STEREO_SCORE_FRAC_BITS + 2;  // -1.0 .. +1.0
  localparam integer Steps = 2 ** (STEREO_SUBPIXEL_BITS - 1);  // |offset| <= half a pixel
  // Side data through the rsqrt: four scores, best_d, five decisions, three thresholds, user.
  localparam integer SideBits = 4 * SB + DB + 5 + 3 * 8 + UserBits;

  input  logic                 clk_i;
  input  logic                 rst_ni;
  input  logic                 flush_i;
  input  logic                 valid_i;
  input  logic [UserBits-1:0]  user_i;
  input  logic signed [SB-1:0] best_i;
  input  logic signed [SB-1:0] best_minus_i;
  input  logic signed [SB-1:0] best_plus_i;
  input  logic signed [SB-1:0] second_i;
  input  logic        [DB-1:0] best_d_i;
  input  logic        [DB-1:0] last_d_i;
  input  logic        [VB-1:0] variance_l_i;
  input  logic        [VB-1:0] texture_var_min_i;
  input  logic        [DB-1:0] disp_min_i;
  input  logic        [DB-1:0] disp_max_i;
  input  logic        [7:0]    score_min_i;
  input  logic        [7:0]    ambiguity_min_i;
  input  logic        [7:0]    reliability_min_i;
  output logic                 valid_o;
  output logic [OutBits-1:0]   disparity16_o;
  output logic [7:0]           reliability_o;
  output logic [7:0]           flags_o;
  output logic [UserBits-1:0]  user_o;

  // ---- Decisions on the inputs (into the rsqrt's side data) --------------------------------
  logic border_in;
  logic low_texture_in;
  logic truncated_in;
  logic range_edge_in;
  logic no_second_in;

  always_comb begin
    // last_d - disp_min < 2: fewer than three candidates.
    border_in      = {1'b0, last_d_i} < {1'b0, disp_min_i} + (DB + 1)'(2);
    low_texture_in = variance_l_i == '0 || variance_l_i < texture_var_min_i;
    truncated_in   = last_d_i < disp_max_i;
    range_edge_in  = best_d_i == disp_min_i || best_d_i == last_d_i;
    no_second_in   = second_i == STEREO_NO_PEAK;
  end

  logic [SideBits-1:0] side_in;
  logic [SideBits-1:0] side2;
  assign side_in = {best_i, best_minus_i, best_plus_i, second_i, best_d_i, border_in,
                    low_texture_in, truncated_in, range_edge_in, no_second_in, score_min_i,
                    ambiguity_min_i, reliability_min_i, user_i};

  // ---- Stages 1-2: left rsqrt ---------------------------------------------------------------
  logic                                    valid2;
  logic        [STEREO_RSQRT_LUT_WIDTH-1:0] mantissa2;
  logic signed [STEREO_RSQRT_EXP_BITS-1:0]  exponent2;

  stereo_rsqrt #(
    .LutFile (LutFile),
    .SideBits(SideBits)
  ) u_rsqrt (
    .clk_i     (clk_i),
    .rst_ni    (rst_ni),
    .flush_i   (flush_i),
    .valid_i   (valid_i),
    .variance_i(variance_l_i),
    .side_i    (side_in),
    .valid_o   (valid2),
    .mantissa_o(mantissa2),
    .exponent_o(exponent2),
    .side_o    (side2)
  );

  logic signed [SB-1:0] best2;
  logic signed [SB-1:0] best_minus2;
  logic signed [SB-1:0] best_plus2;
  logic signed [SB-1:0] second2;
  logic        [DB-1:0] best_d2;
  logic                 border2;
  logic                 low_texture2;
  logic                 truncated2;
  logic                 range_edge2;
  logic                 no_second2;
  logic        [7:0]    score_min2;
  logic        [7:0]    ambiguity_min2;
  logic        [7:0]    reliability_min2;
  logic [UserBits-1:0]  user2;
  assign {best2, best_minus2, best_plus2, second2, best_d2, border2, low_texture2, truncated2,
          range_edge2, no_second2, score_min2, ambiguity_min2, reliability_min2, user2} = side2;

  // ---- Stage 3: normalize the four peak scores ----------------------------------------------
  logic signed [NccBits-1:0] c_peak_d;
  logic signed [NccBits-1:0] c_minus_d;
  logic signed [NccBits-1:0] c_plus_d;
  logic signed [NccBits-1:0] c_second_raw;
  logic signed [NccBits-1:0] c_second_d;

  stereo_normalize_score u_norm_peak (
    .score_i   (best2),
    .mantissa_i(mantissa2),
    .exponent_i(exponent2),
    .ncc_o     (c_peak_d)
  );
  stereo_normalize_score u_norm_minus (
    .score_i   (best_minus2),
    .mantissa_i(mantissa2),
    .exponent_i(exponent2),
    .ncc_o     (c_minus_d)
  );
  stereo_normalize_score u_norm_plus (
    .score_i   (best_plus2),
    .mantissa_i(mantissa2),
    .exponent_i(exponent2),
    .ncc_o     (c_plus_d)
  );
  stereo_normalize_score u_norm_second (
    .score_i   (second2),
    .mantissa_i(mantissa2),
    .exponent_i(exponent2),
    .ncc_o     (c_second_raw)
  );
  localparam logic signed [NccBits-1:0] NccMinusOne = NccBits'(-STEREO_SCORE_ONE);
  assign c_second_d = no_second2 ? NccMinusOne : c_second_raw;

  logic                      valid3_q;
  logic signed [NccBits-1:0] c_peak3_q;
  logic signed [NccBits-1:0] c_minus3_q;
  logic signed [NccBits-1:0] c_plus3_q;
  logic signed [NccBits-1:0] c_second3_q;
  logic        [DB-1:0]      best_d3_q;
  logic                      border3_q;
  logic                      low_texture3_q;
  logic                      truncated3_q;
  logic                      range_edge3_q;
  logic        [7:0]         score_min3_q;
  logic        [7:0]         ambiguity_min3_q;
  logic        [7:0]         reliability_min3_q;
  logic [UserBits-1:0]       user3_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid3_q           <= 1'b0;
      c_peak3_q          <= '0;
      c_minus3_q         <= '0;
      c_plus3_q          <= '0;
      c_second3_q        <= '0;
      best_d3_q          <= '0;
      border3_q          <= 1'b0;
      low_texture3_q     <= 1'b0;
      truncated3_q       <= 1'b0;
      range_edge3_q      <= 1'b0;
      score_min3_q       <= '0;
      ambiguity_min3_q   <= '0;
      reliability_min3_q <= '0;
      user3_q            <= '0;
    end else begin
      valid3_q           <= valid2 && !flush_i;
      c_peak3_q          <= c_peak_d;
      c_minus3_q         <= c_minus_d;
      c_plus3_q          <= c_plus_d;
      c_second3_q        <= c_second_d;
      best_d3_q          <= best_d2;
      border3_q          <= border2;
      low_texture3_q     <= low_texture2;
      truncated3_q       <= truncated2;
      range_edge3_q      <= range_edge2;
      score_min3_q       <= score_min2;
      ambiguity_min3_q   <= ambiguity_min2;
      reliability_min3_q <= reliability_min2;
      user3_q            <= user2;
    end
  end

  // ---- Stage 4: sub-pixel offset, reliability terms, threshold flags ------------------------
  localparam integer DiffBits = NccBits + 2;  // c - c': -2.0 .. +2.0, one spare bit
  localparam integer CurvBits = NccBits + 2;  // 2 c0 - c- - c+: -4.0 .. +4.0
  localparam integer CmpBits = DiffBits + STEREO_SUBPIXEL_BITS + 1;  // (2k-1) den, 16 |num|
  localparam integer TexBits = CurvBits + NccBits;
  localparam integer OffBits = STEREO_SUBPIXEL_BITS + 1;  // -Steps .. +Steps

  // Yosys 0.23 does not sign-extend size casts of signed values: extensions are written out.
  localparam logic signed [TexBits-1:0] TexSat = TexBits'(255);
  localparam logic signed [DiffBits-1:0] AmbSat = DiffBits'(255);

  logic signed [CurvBits-1:0] c_peak_x;
  logic signed [CurvBits-1:0] c_minus_x;
  logic signed [CurvBits-1:0] c_plus_x;
  logic signed [CurvBits-1:0] c_second_x;
  logic signed [CurvBits-1:0] c_low_x;
  logic signed [DiffBits-1:0] num;
  logic signed [DiffBits-1:0] den;
  logic signed [NccBits-1:0]  c_low;
  logic signed [DiffBits-1:0] abs_num;
  logic        [CmpBits-1:0]  num16;
  logic        [OffBits-1:0]  mag;
  logic signed [OffBits-1:0]  offset_d;
  logic signed [CurvBits-1:0] curvature;
  logic signed [DiffBits-1:0] margin;
  logic signed [NccBits-1:0]  peak_pos;
  logic signed [TexBits-1:0]  tex_prod;
  logic signed [TexBits-1:0]  tex_shifted;
  logic signed [DiffBits-1:0] amb_shifted;
  logic        [7:0]          tex_rel_d;
  logic        [7:0]          amb_rel_d;
  logic                       ambiguous_d;
  logic                       low_score_d;

  always_comb begin
    c_peak_x = {{(CurvBits - NccBits){c_peak3_q[NccBits-1]}}, c_peak3_q};
    c_minus_x = {{(CurvBits - NccBits){c_minus3_q[NccBits-1]}}, c_minus3_q};
    c_plus_x = {{(CurvBits - NccBits){c_plus3_q[NccBits-1]}}, c_plus3_q};
    c_second_x = {{(CurvBits - NccBits){c_second3_q[NccBits-1]}}, c_second3_q};
    c_low = (c_minus3_q < c_plus3_q) ? c_minus3_q : c_plus3_q;
    c_low_x = {{(CurvBits - NccBits){c_low[NccBits-1]}}, c_low};
    num = c_plus_x - c_minus_x;
    den = c_peak_x - c_low_x;
    abs_num = (num < 0) ? -num : num;
    num16 = CmpBits'(abs_num) << STEREO_SUBPIXEL_BITS;
    // mag = floor((16 |num| + den) / (2 den)) = #{k in 1..Steps : 16 |num| >= (2k-1) den}
    // while |num| <= den (a peak); 0 when den <= 0.
    mag = '0;
    if (den > 0) begin
      for (int k = 1; k <= Steps; k++) begin
        if (num16 >= CmpBits'(den) * CmpBits'(2 * k - 1)) mag = mag + OffBits'(1);
      end
    end
    offset_d = (num < 0) ? -$signed(mag) : $signed(mag);

    curvature = c_peak_x + c_peak_x - c_minus_x - c_plus_x;
    margin = c_peak_x - c_second_x;
    peak_pos = (c_peak3_q > 0) ? c_peak3_q : '0;
    tex_prod = {{(TexBits - CurvBits){curvature[CurvBits-1]}}, curvature} *
               {{(TexBits - NccBits){1'b0}}, peak_pos};
    tex_shifted = tex_prod >>> STEREO_TEXTURE_REL_SHIFT;
    tex_rel_d = (tex_shifted > TexSat) ? 8'd255 : tex_shifted[7:0];
    amb_shifted = margin >>> STEREO_AMBIGUITY_REL_SHIFT;
    amb_rel_d = (amb_shifted > AmbSat) ? 8'd255 : amb_shifted[7:0];
    ambiguous_d = margin < $signed(DiffBits'({ambiguity_min3_q, STEREO_THRESHOLD_SHIFT'(0)}));
    low_score_d = c_peak3_q < $signed(NccBits'({score_min3_q, STEREO_THRESHOLD_SHIFT'(0)}));
  end

  logic                      valid4_q;
  logic signed [OffBits-1:0] offset4_q;
  logic        [DB-1:0]      best_d4_q;
  logic        [7:0]         tex_rel4_q;
  logic        [7:0]         amb_rel4_q;
  logic                      border4_q;
  logic                      low_texture4_q;
  logic                      truncated4_q;
  logic                      range_edge4_q;
  logic                      ambiguous4_q;
  logic                      low_score4_q;
  logic        [7:0]         reliability_min4_q;
  logic [UserBits-1:0]       user4_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid4_q           <= 1'b0;
      offset4_q          <= '0;
      best_d4_q          <= '0;
      tex_rel4_q         <= '0;
      amb_rel4_q         <= '0;
      border4_q          <= 1'b0;
      low_texture4_q     <= 1'b0;
      truncated4_q       <= 1'b0;
      range_edge4_q      <= 1'b0;
      ambiguous4_q       <= 1'b0;
      low_score4_q       <= 1'b0;
      reliability_min4_q <= '0;
      user4_q            <= '0;
    end else begin
      valid4_q           <= valid3_q && !flush_i;
      offset4_q          <= offset_d;
      best_d4_q          <= best_d3_q;
      tex_rel4_q         <= tex_rel_d;
      amb_rel4_q         <= amb_rel_d;
      border4_q          <= border3_q;
      low_texture4_q     <= low_texture3_q;
      truncated4_q       <= truncated3_q;
      range_edge4_q      <= range_edge3_q;
      ambiguous4_q       <= ambiguous_d;
      low_score4_q       <= low_score_d;
      reliability_min4_q <= reliability_min3_q;
      user4_q            <= user3_q;
    end
  end

  // ---- Stage 5: reliability, flags, VALID ---------------------------------------------------
  logic [OutBits-1:0] whole16;
  logic [OutBits-1:0] disparity16_d;
  logic [7:0]         reliability_d;
  logic [7:0]         flags_d;

  always_comb begin
    whole16 = {best_d4_q, STEREO_SUBPIXEL_BITS'(0)};
    disparity16_d = '0;
    reliability_d = '0;
    flags_d = '0;
    if (border4_q) begin
      flags_d = STEREO_FLAG_BORDER;
    end else begin
      if (low_texture4_q) flags_d = flags_d | STEREO_FLAG_LOW_TEXTURE;
      if (truncated4_q) flags_d = flags_d | STEREO_FLAG_TRUNCATED;
      if (range_edge4_q) begin
        flags_d = flags_d | STEREO_FLAG_RANGE_EDGE;
        disparity16_d = whole16;
      end else begin
        disparity16_d = whole16 + {{(OutBits - OffBits){offset4_q[OffBits-1]}}, offset4_q};
        if (ambiguous4_q) flags_d = flags_d | STEREO_FLAG_AMBIGUOUS;
        if (low_score4_q) flags_d = flags_d | STEREO_FLAG_LOW_SCORE;
        if (!low_texture4_q) begin
          reliability_d = (tex_rel4_q < amb_rel4_q) ? tex_rel4_q : amb_rel4_q;
        end
        if (flags_d == '0 && reliability_d >= reliability_min4_q) flags_d = STEREO_FLAG_VALID;
      end
    end
  end

  logic               valid5_q;
  logic [OutBits-1:0] disparity16_q;
  logic [7:0]         reliability_q;
  logic [7:0]         flags_q;
  logic [UserBits-1:0] user5_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid5_q      <= 1'b0;
      disparity16_q <= '0;
      reliability_q <= '0;
      flags_q       <= '0;
      user5_q       <= '0;
    end else begin
      valid5_q      <= valid4_q && !flush_i;
      disparity16_q <= disparity16_d;
      reliability_q <= reliability_d;
      flags_q       <= flags_d;
      user5_q       <= user4_q;
    end
  end

  assign valid_o       = valid5_q;
  assign disparity16_o = disparity16_q;
  assign reliability_o = reliability_q;
  assign flags_o       = flags_q;
  assign user_o        = user5_q;
endmodule
