// SPDX-License-Identifier: Apache-2.0
// Stages 4 and 6 of hls_cpp/README.md, bit for bit hls::finish_pixel(search, last_d,
// right_best_d, params): BORDER when fewer than three levels were searched, TRUNCATED when the
// search stopped before hi, RANGE_EDGE at an end of the range; otherwise the equiangular
// sub-pixel offset (comparators of 16 |num| against (2k-1) den, k = 1..8), LR_MISMATCH
// (|best - right best| > LR_MAX_DIFF), AMBIGUOUS (256 (c2 - cb) <= UNIQUENESS c2, the one
// multiplier: 8 x 13 bits), the reliability min(255, (c2 - cb) >> 2) and VALID (no flag but
// TRUNCATED, reliability >= RELIABILITY_MIN).
//
// Disparities are absolute levels (LB bits, 0 .. 126); the output disparity is relative to
// DISP_OFFSET. Expects what stereo_min_search delivers: best <= minus, plus, second, and
// best_d in lo .. last_d when last_d >= lo + 2. Four edges, so that no path between registers
// chains more than a comparison and an addition: 1 the range tests, the fit's terms, the
// margin and the product; 2 the flags, the reliability and the odd multiples of den; 3 the
// fit's comparators and their count; 4 the disparity. Outputs 4 rising edges after the input;
// user_i rides along.
module stereo_pixel_finish (
  clk_i,
  rst_ni,
  flush_i,
  valid_i,
  user_i,
  best_i,
  minus_i,
  plus_i,
  second_i,
  best_d_i,
  last_d_i,
  right_best_d_i,
  disp_offset_i,
  disp_min_i,
  disp_max_i,
  uniqueness_i,
  lr_max_diff_i,
  reliability_min_i,
  valid_o,
  disparity16_o,
  reliability_o,
  flags_o,
  user_o
);
`include "stereo_fixed_point.vh"
  parameter integer UserBits = 1;
  localparam integer CostBits = STEREO_COST_BITS;
  localparam integer DB = STEREO_DISP_BITS;
  localparam integer LB = DB + 1;
  localparam integer SubBits = STEREO_SUBPIXEL_BITS;
  localparam integer OutBits = DB + SubBits;
  localparam integer ProdBits = CostBits + STEREO_UNIQUENESS_SHIFT;

  input  logic                clk_i;
  input  logic                rst_ni;
  input  logic                flush_i;
  input  logic                valid_i;
  input  logic [UserBits-1:0] user_i;
  input  logic [CostBits-1:0] best_i;
  input  logic [CostBits-1:0] minus_i;
  input  logic [CostBits-1:0] plus_i;
  input  logic [CostBits-1:0] second_i;
  input  logic [LB-1:0]       best_d_i;
  input  logic [LB-1:0]       last_d_i;
  input  logic [LB-1:0]       right_best_d_i;
  input  logic [DB-1:0]       disp_offset_i;
  input  logic [DB-1:0]       disp_min_i;
  input  logic [DB-1:0]       disp_max_i;
  input  logic [7:0]          uniqueness_i;
  input  logic [DB-1:0]       lr_max_diff_i;
  input  logic [7:0]          reliability_min_i;
  output logic                valid_o;
  output logic [OutBits-1:0]  disparity16_o;
  output logic [7:0]          reliability_o;
  output logic [7:0]          flags_o;
  output logic [UserBits-1:0] user_o;

  // ---- Edge 1: range tests, sub-pixel terms, margin and the uniqueness product ---------------
  logic [LB-1:0]       lo;
  logic [LB-1:0]       hi;
  logic                border_d;
  logic                truncated_d;
  logic                edge_d;
  logic [LB-1:0]       rel_d_d;
  logic                num_neg_d;
  logic [CostBits-1:0] num_abs_d;
  logic [CostBits-1:0] den_d;
  logic                lr_fail_d;
  logic [CostBits-1:0] margin_d;
  logic [ProdBits-1:0] uniq_prod_d;
  logic                no_second_d;

  always_comb begin
    lo          = LB'(disp_offset_i) + LB'(disp_min_i);
    hi          = LB'(disp_offset_i) + LB'(disp_max_i);
    border_d    = {1'b0, last_d_i} < {1'b0, lo} + (LB + 1)'(2);
    truncated_d = last_d_i < hi;
    edge_d      = best_d_i == lo || best_d_i == last_d_i;
    rel_d_d     = best_d_i - LB'(disp_offset_i);
    num_neg_d   = minus_i < plus_i;  // num = cm - cp
    num_abs_d   = num_neg_d ? plus_i - minus_i : minus_i - plus_i;
    den_d       = ((minus_i > plus_i) ? minus_i : plus_i) - best_i;
    lr_fail_d   = ((best_d_i > right_best_d_i) ? best_d_i - right_best_d_i
                                               : right_best_d_i - best_d_i)
                  > LB'(lr_max_diff_i);
    margin_d    = second_i - best_i;
    uniq_prod_d = ProdBits'(uniqueness_i) * ProdBits'(second_i);
    no_second_d = second_i == CostBits'(STEREO_COST_NONE);  // nothing vouches for uniqueness
  end

  logic                valid1_q;
  logic [UserBits-1:0] user1_q;
  logic                border1_q;
  logic                truncated1_q;
  logic                edge1_q;
  logic [LB-1:0]       rel_d1_q;
  logic                num_neg1_q;
  logic [CostBits-1:0] num_abs1_q;
  logic [CostBits-1:0] den1_q;
  logic                lr_fail1_q;
  logic [CostBits-1:0] margin1_q;
  logic [ProdBits-1:0] uniq_prod1_q;
  logic                no_second1_q;
  logic [7:0]          reliability_min1_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid1_q <= 1'b0;
    else valid1_q <= valid_i && !flush_i;
  end

  always_ff @(posedge clk_i) begin
    user1_q            <= user_i;
    border1_q          <= border_d;
    truncated1_q       <= truncated_d;
    edge1_q            <= edge_d;
    rel_d1_q           <= rel_d_d;
    num_neg1_q         <= num_neg_d;
    num_abs1_q         <= num_abs_d;
    den1_q             <= den_d;
    lr_fail1_q         <= lr_fail_d;
    margin1_q          <= margin_d;
    uniq_prod1_q       <= uniq_prod_d;
    no_second1_q       <= no_second_d;
    reliability_min1_q <= reliability_min_i;
  end

  // ---- Edge 2: the odd multiples of den, the flags, the reliability -----------------------------
  // offset16 = floor((16 |num| + den) / (2 den)) = #{k = 1..8 : 16 |num| >= (2k - 1) den}; the
  // multiples as one shift and at most one addition or subtraction each (15 = 16 - 1, ...).
  localparam integer MB = CostBits + 5;  // a multiple's width
  logic [8*MB-1:0]     odd_den_d;  // (2k - 1) den at [(k-1)*MB +: MB], k = 1..8
  logic [OutBits-1:0]  base_d;
  logic [7:0]          reliability_d;
  logic [7:0]          flags_d;
  logic                fit_d;  // the V fit's offset applies (computed, not at a range edge)

  always_comb begin : flags_and_multiples
    logic [MB-1:0]       d;
    logic [ProdBits-1:0] margin_scaled;
    logic [7:0]          rel;
    logic [7:0]          flags;
    d = MB'(den1_q);
    odd_den_d[0*MB+:MB] = d;
    odd_den_d[1*MB+:MB] = (d << 1) + d;
    odd_den_d[2*MB+:MB] = (d << 2) + d;
    odd_den_d[3*MB+:MB] = (d << 3) - d;
    odd_den_d[4*MB+:MB] = (d << 3) + d;
    odd_den_d[5*MB+:MB] = (d << 3) + ((d << 1) + d);
    odd_den_d[6*MB+:MB] = (d << 4) - ((d << 1) + d);
    odd_den_d[7*MB+:MB] = (d << 4) - d;
    base_d = OutBits'(rel_d1_q) << SubBits;
    margin_scaled = ProdBits'(margin1_q) << STEREO_UNIQUENESS_SHIFT;
    rel = ((margin1_q >> STEREO_RELIABILITY_SHIFT) > CostBits'(255))
          ? 8'd255 : 8'(margin1_q >> STEREO_RELIABILITY_SHIFT);
    if (no_second1_q) rel = 8'd0;
    flags = truncated1_q ? STEREO_FLAG_TRUNCATED : 8'd0;
    reliability_d = '0;
    fit_d = 1'b0;
    if (border1_q) begin
      flags = STEREO_FLAG_BORDER;
      base_d = '0;
    end else if (edge1_q) begin
      flags = flags | STEREO_FLAG_RANGE_EDGE;
    end else begin
      fit_d = 1'b1;
      if (lr_fail1_q) flags = flags | STEREO_FLAG_LR_MISMATCH;
      if (no_second1_q || margin_scaled <= uniq_prod1_q) flags = flags | STEREO_FLAG_AMBIGUOUS;
      reliability_d = rel;
      // TRUNCATED is informational: the checks guard such a pixel as any other.
      if ((flags & ~STEREO_FLAG_TRUNCATED) == 8'd0 && rel >= reliability_min1_q)
        flags = flags | STEREO_FLAG_VALID;
    end
    flags_d = flags;
  end

  logic                valid2_q;
  logic [UserBits-1:0] user2_q;
  logic [8*MB-1:0]     odd_den2_q;
  logic [MB-1:0]       num16_2_q;
  logic                num_neg2_q;
  logic                den_zero2_q;
  logic                fit2_q;
  logic [OutBits-1:0]  base2_q;
  logic [7:0]          reliability2_q;
  logic [7:0]          flags2_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid2_q <= 1'b0;
    else valid2_q <= valid1_q && !flush_i;
  end

  always_ff @(posedge clk_i) begin
    user2_q        <= user1_q;
    odd_den2_q     <= odd_den_d;
    num16_2_q      <= MB'(num_abs1_q) << 4;
    num_neg2_q     <= num_neg1_q;
    den_zero2_q    <= den1_q == '0;
    fit2_q         <= fit_d;
    base2_q        <= base_d;
    reliability2_q <= reliability_d;
    flags2_q       <= flags_d;
  end

  // ---- Edge 3: the comparators, their count -----------------------------------------------------
  // The multiples grow with k, so the comparisons that hold are k = 1 .. m: a thermometer code,
  // whose count is decoded directly (no adder chain).
  logic [8:1] ge;
  logic [3:0] mag_d;

  always_comb begin
    for (int k = 1; k <= 8; k++) ge[k] = num16_2_q >= odd_den2_q[(k-1)*MB+:MB];
    mag_d[3] = ge[8];
    mag_d[2] = ge[4] && !ge[8];
    mag_d[1] = (ge[2] && !ge[4]) || (ge[6] && !ge[8]);
    mag_d[0] = (ge[1] && !ge[2]) || (ge[3] && !ge[4]) || (ge[5] && !ge[6]) || (ge[7] && !ge[8]);
    if (den_zero2_q || !fit2_q) mag_d = '0;
  end

  logic                valid3_q;
  logic [UserBits-1:0] user3_q;
  logic [3:0]          mag3_q;
  logic                num_neg3_q;
  logic [OutBits-1:0]  base3_q;
  logic [7:0]          reliability3_q;
  logic [7:0]          flags3_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid3_q <= 1'b0;
    else valid3_q <= valid2_q && !flush_i;
  end

  always_ff @(posedge clk_i) begin
    user3_q        <= user2_q;
    mag3_q         <= mag_d;
    num_neg3_q     <= num_neg2_q;
    base3_q        <= base2_q;
    reliability3_q <= reliability2_q;
    flags3_q       <= flags2_q;
  end

  // ---- Edge 4: the disparity ------------------------------------------------------------------
  logic                valid4_q;
  logic [UserBits-1:0] user4_q;
  logic [OutBits-1:0]  disparity16_q;
  logic [7:0]          reliability_q;
  logic [7:0]          flags_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid4_q <= 1'b0;
    else valid4_q <= valid3_q && !flush_i;
  end

  always_ff @(posedge clk_i) begin
    user4_q       <= user3_q;
    disparity16_q <= num_neg3_q ? base3_q - OutBits'(mag3_q) : base3_q + OutBits'(mag3_q);
    reliability_q <= reliability3_q;
    flags_q       <= flags3_q;
  end

  assign valid_o       = valid4_q;
  assign disparity16_o = disparity16_q;
  assign reliability_o = reliability_q;
  assign flags_o       = flags_q;
  assign user_o        = user4_q;
endmodule
