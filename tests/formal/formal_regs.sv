// SPDX-License-Identifier: Apache-2.0
// Formal harness of the register path (scripts/formal.sh regs): rtl/stereo_mcu_bus.sv, the
// generated stereo_regs.sv and rtl/stereo_param_set.sv, connected as in stereo_engine, with
// the 8051's pins, the hardware status inputs and the camera's frame starts free, and a reset
// in the first step. Proven by k-induction:
//   - strobes: bus_wr / bus_rd last one clock (one register access per MOVX);
//   - read-only: a bus write to a read-only or unmapped address (or no write) changes no rw
//     field, and a read of a read-only register returns the hardware's value or the map's
//     constant, whatever was written;
//   - shadow: the frame's set changes only at a frame start taken without CTRL.PARAM_HOLD;
//   - whole: after a frame start the set is either all of the registers' values of that clock
//     (PARAM_HOLD low, the set consistent) or all of the previous set's, never a mix;
//   - legal: the set is always consistent (every field in range, DISP_MAX >= DISP_MIN + 2,
//     DISP_OFFSET + DISP_MIN <= Width - 2 Reach - 3), written here independently of the RTL;
//   - PARAMS_PENDING: set by a shadowed write, cleared by a commit without one.
module formal_regs (
  input logic       clk_i,
  input logic       rst_ni,
  input logic       mcu_cs_ni,
  input logic       mcu_rd_ni,
  input logic       mcu_wr_ni,
  input logic [7:0] mcu_addr_i,
  input logic [7:0] mcu_data_i,
  input logic       cam_frame_start_i,  // the camera's first pixel of a frame is taken
  input logic [4:0] status_i,
  input logic [7:0] frame_count_lo_i,
  input logic [7:0] frame_count_hi_i,
  input logic [1:0] rect_status_i
);
`include "stereo_regs.vh"
  // A narrow image makes the DISP_OFFSET + DISP_MIN bound bite (Reach 7: at most 23).
  localparam integer Width = 40;
  localparam integer Window = 9;
  localparam logic [7:0] WindowValue = 8'd9;
  localparam logic [7:0] UnitsValue = 8'd64;
  localparam logic [7:0] BandValue = 8'd32;

  logic [7:0] mcu_data;
  logic       mcu_data_oe;
  logic       bus_wr;
  logic       bus_rd;
  logic [7:0] bus_addr;
  logic [7:0] bus_wdata;
  logic [7:0] bus_rdata;

  stereo_mcu_bus u_bus (
    .clk_i        (clk_i),
    .rst_ni       (rst_ni),
    .mcu_cs_ni    (mcu_cs_ni),
    .mcu_rd_ni    (mcu_rd_ni),
    .mcu_wr_ni    (mcu_wr_ni),
    .mcu_addr_i   (mcu_addr_i),
    .mcu_data_i   (mcu_data_i),
    .mcu_data_o   (mcu_data),
    .mcu_data_oe_o(mcu_data_oe),
    .bus_wr_o     (bus_wr),
    .bus_rd_o     (bus_rd),
    .bus_addr_o   (bus_addr),
    .bus_wdata_o  (bus_wdata),
    .bus_rdata_i  (bus_rdata)
  );

  logic       commit;
  logic       params_pending;
  logic       ctrl_enable;
  logic       ctrl_soft_reset;
  logic       ctrl_param_hold;
  logic [5:0] disp_min;
  logic [5:0] disp_max;
  logic [5:0] disp_offset;
  logic [7:0] uniqueness;
  logic [5:0] lr_max_diff;
  logic [7:0] reliability_min;
  logic [1:0] output_mode;
  logic [7:0] scratch;
  logic       rect_enable;
  logic       map_swap;
  logic [7:0] map_addr_lo;
  logic [4:0] map_addr_hi;
  logic [7:0] map_data;

  stereo_regs u_regs (
    .clk_i                     (clk_i),
    .rst_ni                    (rst_ni),
    .bus_wr_i                  (bus_wr),
    .bus_rd_i                  (bus_rd),
    .bus_addr_i                (bus_addr),
    .bus_wdata_i               (bus_wdata),
    .bus_rdata_o               (bus_rdata),
    .commit_i                  (commit),
    .params_pending_o          (params_pending),
    .ctrl_enable_o             (ctrl_enable),
    .ctrl_soft_reset_o         (ctrl_soft_reset),
    .ctrl_param_hold_o         (ctrl_param_hold),
    .status_in_frame_i         (status_i[0]),
    .status_params_pending_i   (status_i[1]),
    .status_overflow_i         (status_i[2]),
    .status_sync_lost_i        (status_i[3]),
    .status_params_rejected_i  (status_i[4]),
    .disp_min_o                (disp_min),
    .disp_max_o                (disp_max),
    .disp_offset_o             (disp_offset),
    .uniqueness_o              (uniqueness),
    .lr_max_diff_o             (lr_max_diff),
    .reliability_min_o         (reliability_min),
    .output_mode_o             (output_mode),
    .frame_count_lo_i          (frame_count_lo_i),
    .frame_count_hi_i          (frame_count_hi_i),
    .window_i                  (WindowValue),
    .num_units_i               (UnitsValue),
    .scratch_o                 (scratch),
    .rect_ctrl_enable_o        (rect_enable),
    .map_ctrl_swap_o           (map_swap),
    .rect_status_swap_pending_i(rect_status_i[0]),
    .rect_status_active_map_i  (rect_status_i[1]),
    .rect_band_rows_i          (BandValue),
    .map_addr_lo_o             (map_addr_lo),
    .map_addr_hi_o             (map_addr_hi),
    .map_data_o                (map_data)
  );

  logic       frame_taken;
  logic       rejected;
  logic [5:0] set_disp_min;
  logic [5:0] set_disp_max;
  logic [5:0] set_disp_offset;
  logic [7:0] set_uniqueness;
  logic [5:0] set_lr_max_diff;
  logic [7:0] set_reliability_min;
  logic [1:0] set_output_mode;
  logic       frame_rect_enable;
  assign frame_taken = cam_frame_start_i && ctrl_enable;

  stereo_param_set #(
    .Width (Width),
    .Window(Window)
  ) u_param_set (
    .clk_i                (clk_i),
    .rst_ni               (rst_ni),
    .ctrl_enable_i        (ctrl_enable),
    .param_hold_i         (ctrl_param_hold),
    .frame_taken_i        (frame_taken),
    .reg_disp_min_i       (disp_min),
    .reg_disp_max_i       (disp_max),
    .reg_disp_offset_i    (disp_offset),
    .reg_uniqueness_i     (uniqueness),
    .reg_lr_max_diff_i    (lr_max_diff),
    .reg_reliability_min_i(reliability_min),
    .reg_output_mode_i    (output_mode),
    .reg_rect_enable_i    (rect_enable),
    .commit_o             (commit),
    .rejected_o           (rejected),
    .set_disp_min_o       (set_disp_min),
    .set_disp_max_o       (set_disp_max),
    .set_disp_offset_o    (set_disp_offset),
    .set_uniqueness_o     (set_uniqueness),
    .set_lr_max_diff_o    (set_lr_max_diff),
    .set_reliability_min_o(set_reliability_min),
    .set_output_mode_o    (set_output_mode),
    .rect_enable_o        (frame_rect_enable)
  );

  // ---- Views of the state ---------------------------------------------------------------------
  localparam integer SetBits = 6 + 6 + 6 + 8 + 6 + 8 + 2;
  logic [SetBits-1:0] set;       // the frame's set
  logic [SetBits-1:0] regs_set;  // the shadowed registers, as written
  assign set = {set_disp_min, set_disp_max, set_disp_offset, set_uniqueness, set_lr_max_diff,
                set_reliability_min, set_output_mode};
  assign regs_set = {disp_min, disp_max, disp_offset, uniqueness, lr_max_diff, reliability_min,
                     output_mode};
  // Every rw field (w1p excluded: they read 0 and pulse).
  logic [70:0] rw_fields;
  assign rw_fields = {ctrl_enable, ctrl_param_hold, regs_set, scratch, rect_enable, map_addr_lo,
                      map_addr_hi, map_data};

  function automatic logic consistent(input logic [5:0] dmin, input logic [5:0] dmax,
                                      input logic [5:0] doff, input logic [1:0] mode);
    consistent = dmin <= 6'd61 && dmax >= 6'd2 && mode <= 2'd2 && dmax >= dmin + 6'd2 &&
                 {1'b0, doff} + {1'b0, dmin} <= 7'(Width - 2 * 7 - 3);
  endfunction

  logic regs_ok;  // the registers' set is consistent
  assign regs_ok = consistent(disp_min, disp_max, disp_offset, output_mode);

  logic writable;  // an address with a rw or w1p field
  logic shadowed;  // an address with a shadowed field
  assign shadowed = (bus_addr >= STEREO_DISP_MIN_ADDR && bus_addr <= STEREO_OUTPUT_MODE_ADDR)
                    || bus_addr == STEREO_RECT_CTRL_ADDR;
  assign writable = shadowed || bus_addr == STEREO_CTRL_ADDR || bus_addr == STEREO_SCRATCH_ADDR
                    || bus_addr == STEREO_MAP_CTRL_ADDR || bus_addr == STEREO_MAP_ADDR_LO_ADDR
                    || bus_addr == STEREO_MAP_ADDR_HI_ADDR || bus_addr == STEREO_MAP_DATA_ADDR;

  logic       ro;        // an address with read-only fields (or constants) only
  logic [7:0] ro_value;  // what a read of it must return: the hardware's value or the constant
  always_comb begin
    ro = 1'b1;
    ro_value = 8'h00;
    if (bus_addr == STEREO_ID_ADDR) ro_value = STEREO_ID_RESET;
    else if (bus_addr == STEREO_VERSION_ADDR) ro_value = STEREO_VERSION_RESET;
    else if (bus_addr == STEREO_STATUS_ADDR) ro_value = {3'b000, status_i};
    else if (bus_addr == STEREO_FRAME_COUNT_LO_ADDR) ro_value = frame_count_lo_i;
    else if (bus_addr == STEREO_FRAME_COUNT_HI_ADDR) ro_value = frame_count_hi_i;
    else if (bus_addr == STEREO_WINDOW_ADDR) ro_value = WindowValue;
    else if (bus_addr == STEREO_NUM_UNITS_ADDR) ro_value = UnitsValue;
    else if (bus_addr == STEREO_RECT_STATUS_ADDR) ro_value = {6'd0, rect_status_i};
    else if (bus_addr == STEREO_RECT_BAND_ROWS_ADDR) ro_value = BandValue;
    else ro = 1'b0;
  end

  // ---- Environment ----------------------------------------------------------------------------
  always_comb begin
    if ($initstate) assume (!rst_ni);
  end

  // ---- Properties -----------------------------------------------------------------------------
  // The previous clock's values, held here (not $past) so that every check is combinational on
  // this clock's state and the last one's; prev_valid_q: a clock since the reset.
  logic               prev_valid_q;
  logic               prev_bus_wr_q;
  logic               prev_bus_rd_q;
  logic               prev_writable_q;
  logic               prev_shadowed_q;
  logic [70:0]        prev_rw_fields_q;
  logic               prev_ro_q;
  logic [7:0]         prev_ro_value_q;
  logic [SetBits-1:0] prev_set_q;
  logic [SetBits-1:0] prev_regs_set_q;
  logic               prev_taken_q;
  logic               prev_hold_q;
  logic               prev_regs_ok_q;
  logic               prev_commit_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) prev_valid_q <= 1'b0;
    else prev_valid_q <= 1'b1;
  end
  always_ff @(posedge clk_i) begin
    prev_bus_wr_q      <= bus_wr;
    prev_bus_rd_q      <= bus_rd;
    prev_writable_q    <= writable;
    prev_shadowed_q    <= shadowed;
    prev_rw_fields_q   <= rw_fields;
    prev_ro_q          <= ro;
    prev_ro_value_q    <= ro_value;
    prev_set_q         <= set;
    prev_regs_set_q    <= regs_set;
    prev_taken_q       <= frame_taken;
    prev_hold_q        <= ctrl_param_hold;
    prev_regs_ok_q     <= regs_ok;
    prev_commit_q      <= commit;
  end

  always_comb begin
    if (rst_ni) begin
      p_legal: assert (consistent(set_disp_min, set_disp_max, set_disp_offset, set_output_mode));
    end
    if (rst_ni && prev_valid_q) begin
      p_wr_strobe: assert (!(bus_wr && prev_bus_wr_q));
      p_rd_strobe: assert (!(bus_rd && prev_bus_rd_q));
      // Read-only: no rw field changes without a write to its address.
      if (!(prev_bus_wr_q && prev_writable_q)) begin
        p_ro_rw_kept: assert (rw_fields == prev_rw_fields_q);
        p_ro_w1p_idle: assert (!ctrl_soft_reset && !map_swap);
      end
      if (prev_ro_q) p_ro_read: assert (bus_rdata == prev_ro_value_q);
      // Shadow: the set changes only at a frame start without the hold.
      if (set != prev_set_q) p_shadow: assert (prev_taken_q && !prev_hold_q);
      // Whole: all of the registers' set, or all of the previous one.
      if (prev_taken_q) begin
        if (!prev_hold_q && prev_regs_ok_q) p_whole_taken: assert (set == prev_regs_set_q);
        else p_whole_kept: assert (set == prev_set_q);
      end
      // PARAMS_PENDING.
      if (prev_bus_wr_q && prev_shadowed_q) p_pending_set: assert (params_pending);
      else if (prev_commit_q) p_pending_clear: assert (!params_pending);
    end
  end

  logic unused_formal;
  assign unused_formal = ^{mcu_data, mcu_data_oe, rejected, frame_rect_enable};
endmodule
