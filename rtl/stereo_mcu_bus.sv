// SPDX-License-Identifier: Apache-2.0
// The 8051's external-memory bus (MOVX) to the register bus of stereo_regs.
//
// /CS, /RD and /WR are asynchronous to clk_i; each passes a two-flop synchronizer. A bus cycle
// is active while the synchronized /CS and /RD (or /WR) are both low; in its first clk_i cycle
// bus_rd_o (or bus_wr_o) is high, for that one cycle. The address and the write data are taken
// in clk_i up to that cycle and then held while the bus cycle is active, so bus_addr_o and
// bus_wdata_o are constant around the pulse (and garbage while /CS is high changes nothing).
//
// Reads: stereo_regs registers the register at bus_addr_o into bus_rdata_i. The byte read in
// the bus_rd_o cycle (bus_rdata_i one cycle later) is captured and held on mcu_data_o until
// the next read, so the MCU's latch at /RD rising never sees it change, and the engine can
// latch FRAME_COUNT_HI with bus_rd_o knowing which FRAME_COUNT_LO the MCU gets. mcu_data_oe_o
// (the board's P0 tristate) rises with the synchronized /RD and /CS, and falls with the first
// of them and of the raw /RD and /CS (a gate delay after /RD or /CS rises, not the two or three
// clk_i cycles of the synchronizer: P0 is free before the 8051 puts the next address on it).
//
// Timing the MCU must meet, in clk_i periods T (every bound includes the synchronizer's
// uncertainty of one period):
//   - /RD or /WR low for at least 6 T. A read's byte is on mcu_data_o at most 5 T (plus the
//     clock-to-output delay) after /RD falls (at most 3 T to synchronize, 2 T to read and
//     capture); the sixth T is the setup of the MCU's latch. A write is taken 3 T after /WR
//     falls at most.
//   - /RD and /WR high for at least 2 T between bus cycles (else two cycles merge into one).
//   - /CS low no later than the strobe falls and until it has risen (setup and hold >= 0);
//     /RD and /WR high for at least 2 T before /CS falls and after it rises (a strobe meant for
//     another device must not turn into a cycle here). Otherwise, while /CS is high, /RD, /WR,
//     address and data may do anything.
//   - Address and write data valid no later than the strobe falls and until it has risen
//     (setup and hold >= 0).
//   - /RD and /WR never low at the same time.
// For a classic 12 MHz 8051 (RD low to valid data in 5 tCLCL - 165 ns = 252 ns, MOVX strobes
// 6 tCLCL - 100 ns = 400 ns) that is clk_i >= 24 MHz.
//
// Reset (rst_ni, asynchronous): no bus cycle active, mcu_data_o 0. A strobe already low when
// rst_ni rises counts as a bus cycle once synchronized.
module stereo_mcu_bus (
  input  logic       clk_i,
  input  logic       rst_ni,
  // the MCU's bus, asynchronous to clk_i
  input  logic       mcu_cs_ni,
  input  logic       mcu_rd_ni,
  input  logic       mcu_wr_ni,
  input  logic [7:0] mcu_addr_i,
  input  logic [7:0] mcu_data_i,
  output logic [7:0] mcu_data_o,
  output logic       mcu_data_oe_o,
  // the register bus, synchronous to clk_i
  output logic       bus_wr_o,
  output logic       bus_rd_o,
  output logic [7:0] bus_addr_o,
  output logic [7:0] bus_wdata_o,
  input  logic [7:0] bus_rdata_i
);

  // ---- Synchronizers ------------------------------------------------------------------------
  logic cs_n_meta_q, cs_n_q;
  logic rd_n_meta_q, rd_n_q;
  logic wr_n_meta_q, wr_n_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      cs_n_meta_q <= 1'b1;
      cs_n_q      <= 1'b1;
      rd_n_meta_q <= 1'b1;
      rd_n_q      <= 1'b1;
      wr_n_meta_q <= 1'b1;
      wr_n_q      <= 1'b1;
    end else begin
      cs_n_meta_q <= mcu_cs_ni;
      cs_n_q      <= cs_n_meta_q;
      rd_n_meta_q <= mcu_rd_ni;
      rd_n_q      <= rd_n_meta_q;
      wr_n_meta_q <= mcu_wr_ni;
      wr_n_q      <= wr_n_meta_q;
    end
  end

  // ---- Bus cycles ---------------------------------------------------------------------------
  logic rd_active, wr_active;  // a synchronized read / write cycle addressed to this block
  logic rd_active_q, wr_active_q;
  logic rd_pulse_q;            // the cycle after bus_rd_o: bus_rdata_i is the byte read

  assign rd_active = !rd_n_q && !cs_n_q;
  assign wr_active = !wr_n_q && !cs_n_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      rd_active_q <= 1'b0;
      wr_active_q <= 1'b0;
      rd_pulse_q  <= 1'b0;
    end else begin
      rd_active_q <= rd_active;
      wr_active_q <= wr_active;
      rd_pulse_q  <= bus_rd_o;
    end
  end

  assign bus_rd_o = rd_active && !rd_active_q;
`ifndef STEREOWALK_FORMAL_BUG_BUS_STROBE
  assign bus_wr_o = wr_active && !wr_active_q;
`else
  assign bus_wr_o = wr_active;  // seeded bug: a write strobe for every clock of the cycle
`endif

  // ---- Address and data ---------------------------------------------------------------------
  // Taken every clock until a bus cycle is active (the last sample is the one at the edge that
  // activates it), then held; stable on the 8051 long before that.
  logic [7:0] addr_q;
  logic [7:0] wdata_q;
  logic [7:0] rdata_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      addr_q  <= 8'h00;
      wdata_q <= 8'h00;
      rdata_q <= 8'h00;
    end else begin
      if (!rd_active && !wr_active) begin
        addr_q  <= mcu_addr_i;
        wdata_q <= mcu_data_i;
      end
      if (rd_pulse_q) begin
        rdata_q <= bus_rdata_i;
      end
    end
  end

  assign bus_addr_o    = addr_q;
  assign bus_wdata_o   = wdata_q;
  assign mcu_data_o    = rdata_q;
  assign mcu_data_oe_o = rd_active && !mcu_rd_ni && !mcu_cs_ni;

endmodule
