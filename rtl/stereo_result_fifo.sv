// SPDX-License-Identifier: Apache-2.0
// The video output's result FIFO: a block RAM (synchronous read) with its output register as
// the head, so a word written is visible at rd_data_o two clocks later at the earliest.
//
// wr_valid_i offers a word; it is taken (wr_accept_o) unless the RAM is full, and always
// during flush_i (the flush empties the RAM, so the same clock's word fits). rd_valid_o: the
// head holds the oldest word; rd_pop_i (only with rd_valid_o) takes it. flush_i drops every
// word held (the head included) except the one written in the same clock. count_o: words held,
// RAM and head, FifoDepth + 1 at most. Parameters: FifoDepth a power of two (2 or more), Bits.
// tests/formal/formal_result_fifo.sv proves the count, the flags and the order by k-induction.
module stereo_result_fifo #(
  parameter integer FifoDepth = 4096,
  parameter integer Bits = 26
) (
  input  logic            clk_i,
  input  logic            rst_ni,
  input  logic            flush_i,
  input  logic            wr_valid_i,
  input  logic [Bits-1:0] wr_data_i,
  output logic            wr_accept_o,
  output logic            rd_valid_o,
  output logic [Bits-1:0] rd_data_o,
  input  logic            rd_pop_i,
  output logic [$clog2(FifoDepth)+1:0] count_o
);
  localparam integer FifoBits = $clog2(FifoDepth);

  logic [Bits-1:0]   mem [FifoDepth];
  logic [FifoBits:0] wr_ptr_q;
  logic [FifoBits:0] rd_ptr_q;
  logic [FifoBits:0] ram_count;
  logic              ram_full;
  logic              ram_empty;
  logic              push;
  logic              rd_en;
  logic              head_valid_q;
  logic [Bits-1:0]   head_q;

  // The pointers run modulo 2 FifoDepth: their difference is the RAM's count, FifoDepth full.
  assign ram_count = wr_ptr_q - rd_ptr_q;
`ifdef STEREOWALK_FORMAL_BUG_FIFO_FULL
  assign ram_full  = ram_count > FifoBits'(FifoDepth);  // seeded bug: full one word late
`else
  assign ram_full  = ram_count[FifoBits];
`endif
`ifdef STEREOWALK_FORMAL_BUG_FIFO_EMPTY
  assign ram_empty = 1'b0;  // seeded bug: reads an empty RAM
`else
  assign ram_empty = ram_count == '0;
`endif
  assign push  = wr_valid_i && (!ram_full || flush_i);
  // The head refills in the clock it is taken: one word per clock.
`ifndef STEREOWALK_FORMAL_BUG_FIFO_STALL  // seeded bug: a clock without a head after each pop
  assign rd_en = !flush_i && !ram_empty && (!head_valid_q || rd_pop_i);
`else
  assign rd_en = !flush_i && !ram_empty && !head_valid_q;
`endif

  always_ff @(posedge clk_i) begin
    if (push) mem[wr_ptr_q[FifoBits-1:0]] <= wr_data_i;
  end

  logic [FifoBits-1:0] rd_addr;
`ifdef STEREOWALK_FORMAL_BUG_FIFO_ORDER  // seeded bug: skips a word when two are in the RAM
  assign rd_addr = rd_ptr_q[FifoBits-1:0] + FifoBits'(ram_count == (FifoBits + 1)'(2));
`else
  assign rd_addr = rd_ptr_q[FifoBits-1:0];
`endif
  always_ff @(posedge clk_i) begin
    if (rd_en) head_q <= mem[rd_addr];
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      wr_ptr_q     <= '0;
      rd_ptr_q     <= '0;
      head_valid_q <= 1'b0;
    end else begin
      wr_ptr_q <= wr_ptr_q + {{FifoBits{1'b0}}, push};
      if (flush_i) begin
        rd_ptr_q     <= wr_ptr_q;
        head_valid_q <= 1'b0;
      end else begin
        rd_ptr_q <= rd_ptr_q + {{FifoBits{1'b0}}, rd_en};
        if (rd_en) head_valid_q <= 1'b1;
`ifndef STEREOWALK_FORMAL_BUG_FIFO_POP  // seeded bug: a taken head stays, read twice
        else if (rd_pop_i) head_valid_q <= 1'b0;
`endif
      end
    end
  end

  assign wr_accept_o = push;
  assign rd_valid_o  = head_valid_q;
  assign rd_data_o   = head_q;
  assign count_o     = {1'b0, ram_count} + {{(FifoBits + 1){1'b0}}, head_valid_q};

`ifndef SYNTHESIS
  // Checked from the first clock edge after the first reset (the state is random before it),
  // not during one; no reset net in the assertions (Verilator would see the asynchronous reset
  // used synchronously).
  logic reset_seen_q;
  logic checks_on_q;
  initial reset_seen_q = 1'b0;
  initial checks_on_q = 1'b0;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      reset_seen_q <= 1'b1;
      checks_on_q  <= 1'b0;
    end else begin
      checks_on_q <= reset_seen_q;
    end
  end
  // The pointer difference never exceeds the depth (no overflow), the RAM is never read empty
  // (no underflow), and only a held head is taken.
  a_no_overflow: assert property (@(posedge clk_i) disable iff (!checks_on_q)
                                 ram_count <= (FifoBits + 1)'(FifoDepth));
  a_no_underflow: assert property (@(posedge clk_i) disable iff (!checks_on_q)
                                  !rd_en || !ram_empty);
  a_pop_held: assert property (@(posedge clk_i) disable iff (!checks_on_q)
                              !rd_pop_i || head_valid_q);
`endif

`ifdef FORMAL
  // The invariants on internals that tests/formal/formal_result_fifo.sv cannot reach (Yosys
  // has no hierarchical references): the pointers, and a tracked word. For any pointer value
  // f_addr and word f_data: once f_data is written at f_addr, the RAM holds it while f_addr is
  // between the pointers, and the head is f_data after f_addr is read, until it is taken.
  // With the pointers advancing by one, that is every word out unchanged and in order.
  (* anyconst *) logic [FifoBits:0] f_addr;
  (* anyconst *) logic [Bits-1:0]   f_data;
  logic f_written_q;  // the last word written at f_addr was f_data
  logic f_head_q;     // the head is the word read from f_addr
  logic f_in_ram;
  assign f_in_ram = (f_addr - rd_ptr_q) < ram_count;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      f_written_q <= 1'b0;
      f_head_q    <= 1'b0;
    end else begin
      if (push && wr_ptr_q == f_addr) f_written_q <= wr_data_i == f_data;
      if (flush_i) f_head_q <= 1'b0;
      else if (rd_en) f_head_q <= rd_ptr_q == f_addr && f_written_q;
      else if (rd_pop_i) f_head_q <= 1'b0;
    end
  end

  always_comb begin
    if (rst_ni) begin
      f_pointers: assert (ram_count <= (FifoBits + 1)'(FifoDepth));
      if (f_in_ram && f_written_q) f_word_kept: assert (mem[f_addr[FifoBits-1:0]] == f_data);
      if (f_head_q) f_word_out: assert (head_valid_q && head_q == f_data);
    end
  end
`endif
endmodule
