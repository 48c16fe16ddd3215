// SPDX-License-Identifier: Apache-2.0
// Stage 1 of hls_cpp/README.md for one camera: the 7x7 census code of every pixel
// (hls::census_code). Bit k compares the k-th neighbour of the window (raster order over
// dy = -3..3, dx = -3..3, centre skipped) with the centre: 1 when the neighbour is brighter.
//
// The pixel accepted at (x, y) completes the window centred on (x - 3, y - 3): code_o is that
// centre's code, 3 rising edges after the pixel (read the line RAM, shift the window, code).
// One RAM word per column holds the column's 6 previous rows; the window is 7 registered
// columns of 7 pixels. The stream is continuous: for x < 6 the window wraps into the previous
// row and for y < 6 into the previous frame, and those codes (whose centres lie within 3 of the
// edge) are garbage that the caller never combines into a used cost. Data needs no reset.
module stereo_census (
  clk_i,
  rst_ni,
  valid_i,
  x_i,
  pix_i,
  code_o
);
`include "stereo_fixed_point.vh"
  parameter integer Width = 352;
  localparam integer Rad = STEREO_CENSUS_RADIUS;
  localparam integer Side = 2 * Rad + 1;
  localparam integer CB = STEREO_CENSUS_BITS;
  localparam integer AddrBits = $clog2(Width);
  localparam integer RowBits = 8 * (Side - 1);

  input  logic                clk_i;
  input  logic                rst_ni;
  input  logic                valid_i;
  input  logic [AddrBits-1:0] x_i;
  input  logic [7:0]          pix_i;
  output logic [CB-1:0]       code_o;

  // ---- Column RAM: rows y-6 .. y-1 of each column, row y-6+k in bits [8k +: 8] ---------------
  logic [RowBits-1:0]  mem [Width];
  logic [RowBits-1:0]  rows1_q;
  logic [AddrBits-1:0] x1_q;
  logic [7:0]          pix1_q;
  logic                valid1_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid1_q <= 1'b0;
    else valid1_q <= valid_i;
  end

  always_ff @(posedge clk_i) begin
    if (valid_i) begin
      rows1_q <= mem[x_i];
      x1_q    <= x_i;
      pix1_q  <= pix_i;
    end
    if (valid1_q) mem[x1_q] <= {pix1_q, rows1_q[RowBits-1:8]};
  end

  // ---- Window: Side columns; win_q[c] is column x - (Side-1) + c, its row y - (Side-1) + r in
  // bits [8r +: 8] (one packed word per column: Yosys takes no unpacked sub-array assignment).
  logic [8*Side-1:0] win_q [Side];

  always_ff @(posedge clk_i) begin
    if (valid1_q) begin
      for (int c = 0; c < Side - 1; c++) win_q[c] <= win_q[c+1];
      win_q[Side-1] <= {pix1_q, rows1_q};
    end
  end

  // ---- Code of the window's centre ------------------------------------------------------------
  logic [CB-1:0] code_d;
  logic [CB-1:0] code_q;

  // Bit k = Side * r + c, minus 1 past the centre.
  always_comb begin
    code_d = '0;
    for (int r = 0; r < Side; r++) begin
      for (int c = 0; c < Side; c++) begin
        if (Side * r + c < Side * Rad + Rad)
          code_d[Side*r+c] = win_q[c][8*r+:8] > win_q[Rad][8*Rad+:8];
        if (Side * r + c > Side * Rad + Rad)
          code_d[Side*r+c-1] = win_q[c][8*r+:8] > win_q[Rad][8*Rad+:8];
      end
    end
  end

  always_ff @(posedge clk_i) code_q <= code_d;

  assign code_o = code_q;
endmodule
