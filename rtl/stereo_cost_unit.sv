// SPDX-License-Identifier: Apache-2.0
// One disparity unit of stage 2 (hls_cpp/README.md): the Hamming distance of a left census code
// and the right code d columns to its left, summed over the window's Window rows per column
// (column sums in a RAM of one word per column) and over Window columns along the row (a running
// box over a Window-deep shift register of column sums).
//
// Per element (one per clock at most, a census code pair of the entering row and of the row
// leaving the window, Window rows earlier, at the same column):
//   col(x) = (col_reset_i ? 0 : col(x)) + h(l_in, r_in) - (leave_i ? h(l_out, r_out) : 0)
//   box    = (box_reset_i ? 0 : box)    + col(x)       - (box_full_i ? col(x - Window) : 0)
// cost_o is the box after the element, 2 rising edges after it. The sums are kept modulo
// 2^bits: a garbage column (codes near the image edge) that enters a box leaves it again
// exactly, so every used cost is exact whatever the RAM held. Data needs no reset.
module stereo_cost_unit (
  clk_i,
  rst_ni,
  valid_i,
  x_i,
  col_reset_i,
  leave_i,
  box_reset_i,
  box_full_i,
  l_in_i,
  r_in_i,
  l_out_i,
  r_out_i,
  cost_o
);
`include "stereo_fixed_point.vh"
  parameter integer Width = 352;
  parameter integer Window = 9;
  localparam integer CB = STEREO_CENSUS_BITS;
  localparam integer HB = STEREO_HAMMING_BITS;
  localparam integer AddrBits = $clog2(Width);
  localparam integer ColBits = $clog2(Window * CB + 1);
  localparam integer CostBits = STEREO_COST_BITS;

  input  logic                clk_i;
  input  logic                rst_ni;
  input  logic                valid_i;
  input  logic [AddrBits-1:0] x_i;
  input  logic                col_reset_i;
  input  logic                leave_i;
  input  logic                box_reset_i;
  input  logic                box_full_i;
  input  logic [CB-1:0]       l_in_i;
  input  logic [CB-1:0]       r_in_i;
  input  logic [CB-1:0]       l_out_i;
  input  logic [CB-1:0]       r_out_i;
  output logic [CostBits-1:0] cost_o;

  function automatic logic [HB-1:0] popcount(input logic [CB-1:0] v);
    popcount = '0;
    for (int i = 0; i < CB; i++) popcount = popcount + HB'(v[i]);
  endfunction

  // ---- Stage A: Hamming distances, column RAM read ------------------------------------------
  logic [ColBits-1:0]  mem [Width];
  logic [ColBits-1:0]  col_old_q;
  logic [HB-1:0]       h_in_q;
  logic [HB-1:0]       h_out_q;
  logic [AddrBits-1:0] x_q;
  logic                col_reset_q;
  logic                leave_q;
  logic                box_reset_q;
  logic                box_full_q;
  logic                valid_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid_q <= 1'b0;
    else valid_q <= valid_i;
  end

  always_ff @(posedge clk_i) begin
    if (valid_i) begin
      col_old_q   <= mem[x_i];
      h_in_q      <= popcount(l_in_i ^ r_in_i);
      h_out_q     <= popcount(l_out_i ^ r_out_i);
      x_q         <= x_i;
      col_reset_q <= col_reset_i;
      leave_q     <= leave_i;
      box_reset_q <= box_reset_i;
      box_full_q  <= box_full_i;
    end
  end

  // ---- Stage B: column sum, RAM write, running box ------------------------------------------
  logic [ColBits-1:0]  col_new;
  logic [ColBits-1:0]  cols_q [Window];
  logic [CostBits-1:0] box_d;
  logic [CostBits-1:0] box_q;

  always_comb begin
    col_new = (col_reset_q ? '0 : col_old_q) + ColBits'(h_in_q)
              - (leave_q ? ColBits'(h_out_q) : '0);
    box_d = (box_reset_q ? '0 : box_q) + CostBits'(col_new)
            - (box_full_q ? CostBits'(cols_q[Window-1]) : '0);
  end

  always_ff @(posedge clk_i) begin
    if (valid_q) begin
      mem[x_q] <= col_new;
      cols_q[0] <= col_new;
      for (int k = 1; k < Window; k++) cols_q[k] <= cols_q[k-1];
      box_q <= box_d;
    end
  end

  assign cost_o = box_q;
endmodule
