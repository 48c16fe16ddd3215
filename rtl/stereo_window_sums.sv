// One camera's window statistics (hls_cpp/README.md stage 1): per image column the sum and the
// sum of squares over the window's rows, kept in block RAM and updated as the window moves down
// (add the entering row's pixel, subtract the leaving row's), then the horizontal box over the
// last Window columns as a running sum, and the variance N*Q - S^2.
//
// Stream contract (the core's element pipeline; only first-pass elements, one per pixel):
//   stage 0: valid_i, x_i, y_zero_i (first row of the frame: the column sums start at 0),
//            x_zero_i (first column: the box starts at 0), x_full_i (x >= Window: a column
//            leaves the box), pix_i (the entering pixel, row y)
//   stage 1: leave_i (the pixel of row y - Window, or 0 while y < Window)
//   stage 4: sum_o (S), variance_o (N*Q - S^2) of the window whose newest column is x_i;
//            they stay until the next valid element reaches stage 4.
// Values for x < Window - 1 or y < Window - 1 mix rows or columns that are not in the window:
// the caller ignores them. No state has to be reset: each frame and each row starts afresh.
module stereo_window_sums (
  clk_i,
  valid_i,
  x_i,
  y_zero_i,
  x_zero_i,
  x_full_i,
  pix_i,
  leave_i,
  sum_o,
  variance_o
);
`include "stereo_fixed_point.vh"
  parameter integer Width = 352;
  parameter integer Window = 7;
  localparam integer N = Window * Window;
  localparam integer XBits = $clog2(Width);
  localparam integer ColSumBits = $clog2(Window * 255 + 1);
  localparam integer ColSqBits = $clog2(Window * 255 * 255 + 1);
  localparam integer SumBits = $clog2(N * 255 + 1);
  localparam integer SqBits = $clog2(N * 255 * 255 + 1);
  localparam integer VB = STEREO_VARIANCE_BITS;

  input  logic               clk_i;
  input  logic               valid_i;
  input  logic [XBits-1:0]   x_i;
  input  logic               y_zero_i;
  input  logic               x_zero_i;
  input  logic               x_full_i;
  input  logic [7:0]         pix_i;
  input  logic [7:0]         leave_i;
  output logic [SumBits-1:0] sum_o;
  output logic [VB-1:0]      variance_o;

  // ---- Stage 0 -> 1: column RAM read ---------------------------------------------------------
  logic [ColSumBits+ColSqBits-1:0] col_mem [Width];
  logic [ColSumBits+ColSqBits-1:0] col_old1_q;
  logic                            valid1_q;
  logic [XBits-1:0]                x1_q;
  logic                            y_zero1_q;
  logic                            x_zero1_q;
  logic                            x_full1_q;
  logic [7:0]                      pix1_q;

  always_ff @(posedge clk_i) begin
    if (valid_i) col_old1_q <= col_mem[x_i];
    valid1_q  <= valid_i;
    x1_q      <= x_i;
    y_zero1_q <= y_zero_i;
    x_zero1_q <= x_zero_i;
    x_full1_q <= x_full_i;
    pix1_q    <= pix_i;
  end

  // ---- Stage 1: column update, written back ----------------------------------------------------
  logic [ColSumBits-1:0] col_sum_d;
  logic [ColSqBits-1:0]  col_sq_d;
  logic [15:0]           pix_sq;
  logic [15:0]           leave_sq;

  always_comb begin
    pix_sq = 16'(pix1_q) * 16'(pix1_q);
    leave_sq = 16'(leave_i) * 16'(leave_i);
    col_sum_d = (y_zero1_q ? '0 : col_old1_q[ColSumBits+ColSqBits-1:ColSqBits])
                + ColSumBits'(pix1_q) - ColSumBits'(leave_i);
    col_sq_d = (y_zero1_q ? '0 : col_old1_q[ColSqBits-1:0]) + ColSqBits'(pix_sq)
               - ColSqBits'(leave_sq);
  end

  logic                  valid2_q;
  logic                  x_zero2_q;
  logic                  x_full2_q;
  logic [ColSumBits-1:0] col_sum2_q;
  logic [ColSqBits-1:0]  col_sq2_q;

  always_ff @(posedge clk_i) begin
    if (valid1_q) col_mem[x1_q] <= {col_sum_d, col_sq_d};
    valid2_q   <= valid1_q;
    x_zero2_q  <= x_zero1_q;
    x_full2_q  <= x_full1_q;
    col_sum2_q <= col_sum_d;
    col_sq2_q  <= col_sq_d;
  end

  // ---- Stage 2: horizontal box (running sum over the last Window columns) ---------------------
  logic [ColSumBits-1:0] hist_sum_q [Window];
  logic [ColSqBits-1:0]  hist_sq_q  [Window];
  logic [SumBits-1:0]    box_sum_q;
  logic [SqBits-1:0]     box_sq_q;

  always_ff @(posedge clk_i) begin
    if (valid2_q) begin
      box_sum_q <= (x_zero2_q ? '0 : box_sum_q) + SumBits'(col_sum2_q)
                   - (x_full2_q ? SumBits'(hist_sum_q[Window-1]) : '0);
      box_sq_q <= (x_zero2_q ? '0 : box_sq_q) + SqBits'(col_sq2_q)
                  - (x_full2_q ? SqBits'(hist_sq_q[Window-1]) : '0);
      hist_sum_q[0] <= col_sum2_q;
      hist_sq_q[0] <= col_sq2_q;
      for (int i = 1; i < Window; i++) begin
        hist_sum_q[i] <= hist_sum_q[i-1];
        hist_sq_q[i] <= hist_sq_q[i-1];
      end
    end
  end

  // ---- Stage 3: variance ------------------------------------------------------------------------
  logic [SumBits-1:0] sum4_q;
  logic [VB-1:0]      variance4_q;

  always_ff @(posedge clk_i) begin
    sum4_q <= box_sum_q;
    variance4_q <= VB'(VB'(N) * VB'(box_sq_q) - VB'(box_sum_q) * VB'(box_sum_q));
  end

  assign sum_o      = sum4_q;
  assign variance_o = variance4_q;
endmodule
