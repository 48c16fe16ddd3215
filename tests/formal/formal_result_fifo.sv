// SPDX-License-Identifier: Apache-2.0
// Formal harness of rtl/stereo_result_fifo.sv (scripts/formal.sh result_fifo): every input
// free, reset in the first step, a word taken only when the head holds one. Proven by
// k-induction at a small depth (the properties do not depend on it):
//   - count: count_o equals the words accepted minus the words taken (none after a flush but
//     the one written with it);
//   - no overflow: never more than FifoDepth words in the RAM (count_o <= FifoDepth + 1), and
//     a word is refused exactly when the RAM is full (the full flag), never during a flush;
//   - no underflow: the head is valid only with a word counted (the empty flag), and a word in
//     the RAM reaches the head in the next clock;
//   - order: the tracked-word invariants inside the module (its `ifdef FORMAL).
module formal_result_fifo (
  input logic       clk_i,
  input logic       rst_ni,
  input logic       flush_i,
  input logic       wr_valid_i,
  input logic [3:0] wr_data_i,
  input logic       rd_pop_i
);
  localparam integer FifoDepth = 4;
  localparam integer CountBits = $clog2(FifoDepth) + 2;

  logic                 wr_accept;
  logic                 rd_valid;
  logic [3:0]           rd_data;
  logic [CountBits-1:0] count;

  stereo_result_fifo #(
    .FifoDepth(FifoDepth),
    .Bits     (4)
  ) u_fifo (
    .clk_i      (clk_i),
    .rst_ni     (rst_ni),
    .flush_i    (flush_i),
    .wr_valid_i (wr_valid_i),
    .wr_data_i  (wr_data_i),
    .wr_accept_o(wr_accept),
    .rd_valid_o (rd_valid),
    .rd_data_o  (rd_data),
    .rd_pop_i   (rd_pop_i),
    .count_o    (count)
  );

  // The environment: a reset first; only a held head is taken.
  always_comb begin
    if ($initstate) assume (!rst_ni);
    assume (!rd_pop_i || rd_valid);
  end

  // Words accepted minus words taken.
  logic [CountBits-1:0] f_count_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) f_count_q <= '0;
    else if (flush_i) f_count_q <= CountBits'(wr_accept);
    else f_count_q <= f_count_q + CountBits'(wr_accept) - CountBits'(rd_pop_i);
  end

  logic [CountBits-1:0] ram_words;
  assign ram_words = count - CountBits'(rd_valid);

  always_comb begin
    if (rst_ni) begin
      p_count: assert (count == f_count_q);
      p_no_overflow: assert (count <= CountBits'(FifoDepth + 1));
      p_full_flag: assert (wr_accept == (wr_valid_i
                                         && (flush_i || ram_words < CountBits'(FifoDepth))));
      p_empty_flag: assert (!rd_valid || count != '0);
    end
  end

  // A word in the RAM with the head empty is read into it at once (no flush, no reset).
  logic f_past_valid_q;
  initial f_past_valid_q = 1'b0;
  always_ff @(posedge clk_i) f_past_valid_q <= 1'b1;
  always_ff @(posedge clk_i) begin
    if (f_past_valid_q && rst_ni && $past(rst_ni) && !$past(flush_i) && $past(ram_words) != '0)
      p_head_fill: assert (rd_valid);
  end
endmodule
