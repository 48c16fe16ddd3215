// SPDX-License-Identifier: Apache-2.0
// The frame parameter set: the shadowed fields of stereo_regs (the software's view, reg_*_i)
// become the set of a frame at its start (frame_taken_i: the camera's first pixel of a frame
// the engine takes), as board::FpgaRegisters::frame_start.
//
// At a frame start the written set is checked (every field in its range, DISP_MAX >= DISP_MIN
// + 2, DISP_OFFSET + DISP_MIN <= Width - 2 Reach - 3, as hls::EngineParams::check). Taken
// whole when it is consistent and CTRL.PARAM_HOLD is low, else the previous set stays (and,
// without the hold, rejected_o pulses). set_*_o: the set of the frame the camera is sending,
// held until the next frame start (the core and the formatter take it from there); it only
// ever holds a consistent set. commit_o: the frame start takes the shadowed set (stereo_regs'
// commit_i, which clears PARAMS_PENDING). rect_enable_o: RECT_CTRL.ENABLE of a frame starting
// now, for the rectifier, which samples it with the frame's first pixel (a frame the engine
// does not take keeps the last set's).
// tests/formal/formal_regs.sv proves these by k-induction with stereo_mcu_bus and stereo_regs.
module stereo_param_set #(
  parameter integer Width = 352,
  parameter integer Window = 9
) (
  input  logic       clk_i,
  input  logic       rst_ni,
  input  logic       ctrl_enable_i,
  input  logic       param_hold_i,
  input  logic       frame_taken_i,
  input  logic [5:0] reg_disp_min_i,
  input  logic [5:0] reg_disp_max_i,
  input  logic [5:0] reg_disp_offset_i,
  input  logic [7:0] reg_uniqueness_i,
  input  logic [5:0] reg_lr_max_diff_i,
  input  logic [7:0] reg_reliability_min_i,
  input  logic [1:0] reg_output_mode_i,
  input  logic       reg_rect_enable_i,
  output logic       commit_o,
  output logic       rejected_o,
  output logic [5:0] set_disp_min_o,
  output logic [5:0] set_disp_max_o,
  output logic [5:0] set_disp_offset_o,
  output logic [7:0] set_uniqueness_o,
  output logic [5:0] set_lr_max_diff_o,
  output logic [7:0] set_reliability_min_o,
  output logic [1:0] set_output_mode_o,
  output logic       rect_enable_o
);
`include "stereo_fixed_point.vh"
`include "stereo_regs.vh"
  localparam integer Reach = STEREO_CENSUS_RADIUS + Window / 2;

  logic [5:0] set_disp_min_q;
  logic [5:0] set_disp_max_q;
  logic [5:0] set_disp_offset_q;
  logic [7:0] set_uniqueness_q;
  logic [5:0] set_lr_max_diff_q;
  logic [7:0] set_reliability_min_q;
  logic [1:0] set_output_mode_q;
  logic       set_rect_enable_q;
  logic       params_ok;
  logic       params_take;  // the frame start takes the shadowed set: not held, and consistent

  // The ranges are the register map's (the 8-bit thresholds use their full range).
  function automatic logic in_range(input logic [7:0] value, input logic [7:0] lo,
                                    input logic [7:0] hi);
    in_range = value >= lo && value <= hi;
  endfunction
  // A set is consistent: hls::EngineParams::check (the simulation asserts it of the held set).
  function automatic logic consistent(input logic [5:0] disp_min, input logic [5:0] disp_max,
                                      input logic [5:0] disp_offset,
                                      input logic [5:0] lr_max_diff,
                                      input logic [1:0] output_mode);
    consistent = in_range(8'(disp_min), 8'(STEREO_DISP_MIN_MIN), 8'(STEREO_DISP_MIN_MAX))
                 && in_range(8'(disp_max), 8'(STEREO_DISP_MAX_MIN), 8'(STEREO_DISP_MAX_MAX))
                 && in_range(8'(disp_offset), 8'(STEREO_DISP_OFFSET_MIN),
                             8'(STEREO_DISP_OFFSET_MAX))
                 && in_range(8'(lr_max_diff), 8'(STEREO_LR_MAX_DIFF_MIN),
                             8'(STEREO_LR_MAX_DIFF_MAX))
                 // DISP_OFFSET + DISP_MIN must leave 3 candidates inside the image.
                 && 32'(disp_offset) + 32'(disp_min) + 2 * Reach + 3 <= Width
                 && in_range(8'(output_mode), 8'(STEREO_OUTPUT_MODE_MIN),
                             8'(STEREO_OUTPUT_MODE_MAX))
`ifndef STEREOWALK_FORMAL_BUG_PARAM_GAP  // seeded bug: DISP_MAX = DISP_MIN + 1 passes
                 && {1'b0, disp_max} >= {1'b0, disp_min} + 7'(STEREO_DISP_RANGE_MIN_GAP);
`else
                 && {1'b0, disp_max} >= {1'b0, disp_min} + 7'(STEREO_DISP_RANGE_MIN_GAP - 1);
`endif
  endfunction

  assign params_ok = consistent(reg_disp_min_i, reg_disp_max_i, reg_disp_offset_i,
                                reg_lr_max_diff_i, reg_output_mode_i);
  // CTRL.PARAM_HOLD: the firmware writes a set over several bus cycles; no frame start in
  // between may take half of it.
`ifndef STEREOWALK_FORMAL_BUG_PARAM_HOLD  // seeded bug: frame starts ignore the hold
  assign params_take = params_ok && !param_hold_i;
`else
  assign params_take = params_ok;
`endif
  assign commit_o    = frame_taken_i && !param_hold_i;
  assign rejected_o  = commit_o && !params_ok;

`ifdef STEREOWALK_FORMAL_BUG_PARAM_WHOLE
  logic [5:0] bug_disp_max_q;
  always_ff @(posedge clk_i) bug_disp_max_q <= reg_disp_max_i;
`endif

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      set_disp_min_q        <= STEREO_DISP_MIN_RESET;
      set_disp_max_q        <= STEREO_DISP_MAX_RESET;
      set_disp_offset_q     <= STEREO_DISP_OFFSET_RESET;
      set_uniqueness_q      <= STEREO_UNIQUENESS_RESET;
      set_lr_max_diff_q     <= STEREO_LR_MAX_DIFF_RESET;
      set_reliability_min_q <= STEREO_RELIABILITY_MIN_RESET;
      set_output_mode_q     <= STEREO_OUTPUT_MODE_RESET;
      set_rect_enable_q     <= STEREO_RECT_CTRL_ENABLE_RESET;
    end else begin
      if (frame_taken_i && params_take) begin
        set_disp_min_q        <= reg_disp_min_i;
`ifndef STEREOWALK_FORMAL_BUG_PARAM_WHOLE  // seeded bug: DISP_MAX as of the clock before
        set_disp_max_q        <= reg_disp_max_i;
`else
        set_disp_max_q        <= bug_disp_max_q;
`endif
        set_disp_offset_q     <= reg_disp_offset_i;
        set_uniqueness_q      <= reg_uniqueness_i;
        set_lr_max_diff_q     <= reg_lr_max_diff_i;
        set_reliability_min_q <= reg_reliability_min_i;
        set_output_mode_q     <= reg_output_mode_i;
        set_rect_enable_q     <= reg_rect_enable_i;
      end
`ifdef STEREOWALK_FORMAL_BUG_PARAM_SHADOW  // seeded bug: UNIQUENESS bypasses the shadow
      set_uniqueness_q <= reg_uniqueness_i;
`endif
    end
  end

  assign set_disp_min_o        = set_disp_min_q;
  assign set_disp_max_o        = set_disp_max_q;
  assign set_disp_offset_o     = set_disp_offset_q;
  assign set_uniqueness_o      = set_uniqueness_q;
  assign set_lr_max_diff_o     = set_lr_max_diff_q;
  assign set_reliability_min_o = set_reliability_min_q;
  assign set_output_mode_o     = set_output_mode_q;
  assign rect_enable_o = (ctrl_enable_i && params_take) ? reg_rect_enable_i : set_rect_enable_q;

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
  // The set a frame computes with is always consistent (reset values included).
  a_set_legal: assert property (@(posedge clk_i) disable iff (!checks_on_q)
      consistent(set_disp_min_q, set_disp_max_q, set_disp_offset_q, set_lr_max_diff_q,
                 set_output_mode_q));
`endif
endmodule
