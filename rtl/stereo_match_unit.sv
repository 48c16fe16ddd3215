// One disparity unit (hls_cpp/README.md stages 1 and 3): for the disparities d = p*NumUnits + u
// of its Passes passes, the column sums of L(x, .) * R(x - d, .) over the window's rows in block
// RAM (one word per column and pass, updated as the window moves down), the horizontal box as a
// running sum over the last Window columns, the covariance C(d) = N*S_LR - S_L*S_R and the score
// floor(C(d) * M_R / 2^15). Every unit of the engine is this module; the core feeds each its
// pixel taps.
//
// Stream contract (one element per pass of each pixel, in order):
//   stage 0: valid_i, addr_i (= pass * Width + x), y_zero_i, x_zero_i, x_full_i (see
//            stereo_window_sums)
//   stage 1: l_in_i, r_in_i (entering row: L(x, y), R(x - d, y)), l_out_i, r_out_i (the row
//            leaving the window, 0 while y < Window)
//   stage 6: sum_l_i (S_L of the pixel's window), sum_r_i and scale_r_i (S_R and M_R of the right
//            window at x - d)
//   stage 7: mask_i (d is searched at this pixel)
//   stage 8: score_o, STEREO_NO_PEAK where not searched
// Scores of columns x < d mix pixels that are not a window pair; the peak search masks them.
module stereo_match_unit (
  clk_i,
  valid_i,
  addr_i,
  y_zero_i,
  x_zero_i,
  x_full_i,
  l_in_i,
  r_in_i,
  l_out_i,
  r_out_i,
  sum_l_i,
  sum_r_i,
  scale_r_i,
  mask_i,
  score_o
);
`include "stereo_fixed_point.vh"
  parameter integer Width = 352;
  parameter integer Window = 7;
  parameter integer Passes = 1;
  localparam integer N = Window * Window;
  localparam integer Depth = Width * Passes;
  localparam integer AddrBits = $clog2(Depth);
  localparam integer ColBits = $clog2(Window * 255 * 255 + 1);
  localparam integer BoxBits = $clog2(N * 255 * 255 + 1);
  localparam integer SumBits = $clog2(N * 255 + 1);
  localparam integer VB = STEREO_VARIANCE_BITS;
  localparam integer SB = STEREO_SCORE_BITS;
  localparam integer ScaleBits = VB;  // M_R < 2^30
  localparam integer ProdBits = SB + ScaleBits + 1;

  input  logic                 clk_i;
  input  logic                 valid_i;
  input  logic [AddrBits-1:0]  addr_i;
  input  logic                 y_zero_i;
  input  logic                 x_zero_i;
  input  logic                 x_full_i;
  input  logic [7:0]           l_in_i;
  input  logic [7:0]           r_in_i;
  input  logic [7:0]           l_out_i;
  input  logic [7:0]           r_out_i;
  input  logic [SumBits-1:0]   sum_l_i;
  input  logic [SumBits-1:0]   sum_r_i;
  input  logic [ScaleBits-1:0] scale_r_i;
  input  logic                 mask_i;
  output logic [SB-1:0]        score_o;

  // ---- Stage 0 -> 1: column RAM read ---------------------------------------------------------
  logic [ColBits-1:0]  col_mem [Depth];
  logic [ColBits-1:0]  col_old1_q;
  logic                valid1_q;
  logic [AddrBits-1:0] addr1_q;
  logic                y_zero1_q;
  logic                x_zero1_q;
  logic                x_full1_q;

  always_ff @(posedge clk_i) begin
    if (valid_i) col_old1_q <= col_mem[addr_i];
    valid1_q  <= valid_i;
    addr1_q   <= addr_i;
    y_zero1_q <= y_zero_i;
    x_zero1_q <= x_zero_i;
    x_full1_q <= x_full_i;
  end

  // ---- Stage 1: column update (entering product in, leaving product out), written back ------
  logic [15:0]        prod_in;
  logic [15:0]        prod_out;
  logic [ColBits-1:0] col_d;

  always_comb begin
    prod_in  = 16'(l_in_i) * 16'(r_in_i);
    prod_out = 16'(l_out_i) * 16'(r_out_i);
    col_d = (y_zero1_q ? '0 : col_old1_q) + ColBits'(prod_in) - ColBits'(prod_out);
  end

  logic               valid2_q;
  logic               x_zero2_q;
  logic               x_full2_q;
  logic [ColBits-1:0] col2_q;

  always_ff @(posedge clk_i) begin
    if (valid1_q) col_mem[addr1_q] <= col_d;
    valid2_q  <= valid1_q;
    x_zero2_q <= x_zero1_q;
    x_full2_q <= x_full1_q;
    col2_q    <= col_d;
  end

  // ---- Stage 2: horizontal box per pass ----------------------------------------------------------
  // hist_q[k] is the column value k + 1 elements back: the same pass Window pixels back is
  // Window * Passes elements back; box_q[Passes - 1] is this pass's box at the previous pixel.
  logic [ColBits-1:0] hist_q [Window*Passes];
  logic [BoxBits-1:0] box_q  [Passes];

  always_ff @(posedge clk_i) begin
    if (valid2_q) begin
      box_q[0] <= (x_zero2_q ? '0 : box_q[Passes-1]) + BoxBits'(col2_q)
                  - (x_full2_q ? BoxBits'(hist_q[Window*Passes-1]) : '0);
      for (int p = 1; p < Passes; p++) box_q[p] <= box_q[p-1];
      hist_q[0] <= col2_q;
      for (int k = 1; k < Window * Passes; k++) hist_q[k] <= hist_q[k-1];
    end
  end

  // ---- Stages 3-5: N * S_LR, delayed to meet the right window's normalization --------------
  logic [VB-1:0] nbox4_q;
  logic [VB-1:0] nbox5_q;
  logic [VB-1:0] nbox6_q;

  always_ff @(posedge clk_i) begin
    nbox4_q <= VB'(VB'(N) * VB'(box_q[0]));
    nbox5_q <= nbox4_q;
    nbox6_q <= nbox5_q;
  end

  // ---- Stage 6: covariance ------------------------------------------------------------------------
  logic signed [SB-1:0]    cov7_q;
  logic [ScaleBits-1:0]    scale7_q;

  always_ff @(posedge clk_i) begin
    cov7_q   <= $signed({{(SB - VB){1'b0}}, nbox6_q})
                - $signed({{(SB - VB){1'b0}}, VB'(VB'(sum_l_i) * VB'(sum_r_i))});
    scale7_q <= scale_r_i;
  end

  // ---- Stage 7: score = floor(C * M_R / 2^15) -----------------------------------------------
  logic signed [ProdBits-1:0] prod;
  logic [SB-1:0]              score8_q;

  logic                       unused_prod;
  assign prod = $signed(cov7_q) * $signed({1'b0, scale7_q});
  // |score| < 2^30: the bits above the score are its sign extension.
  assign unused_prod = ^{prod[ProdBits-1:STEREO_SCORE_SHIFT+SB], prod[STEREO_SCORE_SHIFT-1:0]};

  always_ff @(posedge clk_i) begin
    score8_q <= mask_i ? prod[STEREO_SCORE_SHIFT+:SB] : STEREO_NO_PEAK;
  end

  assign score_o = score8_q;
endmodule
