// SPDX-License-Identifier: Apache-2.0
// Delays the left and right pixel streams by Lines lines of Width pixels: out_o is the pair
// that entered Lines * Width accepted pixels before the current one (the row leaving the
// matching window). One block RAM used read-first as a circular buffer: the word at the
// pointer is read and overwritten in the same cycle. Latency 1: out_o belongs to the pixel
// accepted at the previous rising edge. The caller ignores out_o until Lines rows of the frame
// have entered (the buffer then holds rows of this frame only).
module stereo_line_delay #(
  parameter integer Width = 352,
  parameter integer Lines = 7,
  parameter integer Bits = 16
) (
  input  logic            clk_i,
  input  logic            rst_ni,
  input  logic            valid_i,
  input  logic [Bits-1:0] in_i,
  output logic [Bits-1:0] out_o
);
  localparam integer Depth = Width * Lines;
  localparam integer AddrBits = $clog2(Depth);

  logic [Bits-1:0]     mem [Depth];
  logic [AddrBits-1:0] ptr_q;
  logic [Bits-1:0]     out_q;

  // The pointer is control state (reset); the RAM and its output register are data (no reset).
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) ptr_q <= '0;
    else if (valid_i) ptr_q <= (ptr_q == AddrBits'(Depth - 1)) ? '0 : ptr_q + AddrBits'(1);
  end

  always_ff @(posedge clk_i) begin
    if (valid_i) begin
      out_q <= mem[ptr_q];
      mem[ptr_q] <= in_i;
    end
  end

  assign out_o = out_q;
endmodule
