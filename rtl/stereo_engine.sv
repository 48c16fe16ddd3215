// The stereo FPGA: camera input, block-matching datapath, register block on the
// microcontroller bus, and the BT.656-style video output (docs/video-format.md).
//
//   cam_*   -> stereo_input_sync -> stereo_core -> stereo_bt656_formatter -> video_*
//   mcu_*  <-> stereo_mcu_bus <-> stereo_regs (generated from regmap/stereo_regs.toml)
//
// Shadowed parameters: the register block holds what the microcontroller wrote; at each frame
// start the set is checked (every field in its range, DISP_MAX >= DISP_MIN + 2) and becomes
// the frame's set, or, if inconsistent, the previous set stays and STATUS.PARAMS_REJECTED is
// set. The core keeps one set per frame tag, so a write in mid-frame never reaches that frame.
// Reset: rst_ni asserts asynchronously and releases synchronously (stereo_reset_sync); the
// engine then waits for the next frame start. STATUS sticky bits clear on CTRL.SOFT_RESET.
module stereo_engine (
  clk_i,
  rst_ni,
  cam_valid_i,
  cam_frame_start_i,
  cam_line_start_i,
  cam_left_i,
  cam_right_i,
  cam_ready_o,
  mcu_cs_ni,
  mcu_rd_ni,
  mcu_wr_ni,
  mcu_addr_i,
  mcu_data_i,
  mcu_data_o,
  mcu_data_oe_o,
  video_valid_o,
  video_data_o
);
`include "stereo_fixed_point.vh"
`include "stereo_regs.vh"
  parameter integer Width = 352;
  parameter integer Height = 288;
  parameter integer Window = 7;
  parameter integer NumUnits = 64;
  parameter integer FifoDepth = 2048;
  parameter LutFile = "stereo_rsqrt_lut.memh";
  localparam integer Passes = STEREO_MAX_DISPARITIES / NumUnits;
  localparam integer PassBits = (Passes > 1) ? $clog2(Passes) : 1;
  localparam integer XBits = $clog2(Width + 1);
  localparam integer YBits = $clog2(Height);
  localparam integer DB = STEREO_DISP_BITS;
  localparam integer ResultBits = STEREO_DISP_BITS + STEREO_SUBPIXEL_BITS + 16;

  input  logic        clk_i;
  input  logic        rst_ni;
  input  logic        cam_valid_i;
  input  logic        cam_frame_start_i;
  input  logic        cam_line_start_i;
  input  logic [7:0]  cam_left_i;
  input  logic [7:0]  cam_right_i;
  output logic        cam_ready_o;
  input  logic        mcu_cs_ni;
  input  logic        mcu_rd_ni;
  input  logic        mcu_wr_ni;
  input  logic [7:0]  mcu_addr_i;
  input  logic [7:0]  mcu_data_i;
  output logic [7:0]  mcu_data_o;
  output logic        mcu_data_oe_o;
  output logic        video_valid_o;
  output logic [31:0] video_data_o;

  logic rst_n;
  stereo_reset_sync u_reset_sync (
    .clk_i (clk_i),
    .rst_ni(rst_ni),
    .rst_no(rst_n)
  );

  // ---- Microcontroller bus and registers --------------------------------------------------------
  logic       bus_wr;
  logic       bus_rd;
  logic [7:0] bus_addr;
  logic [7:0] bus_wdata;
  logic [7:0] bus_rdata;

  stereo_mcu_bus u_mcu_bus (
    .clk_i        (clk_i),
    .rst_ni       (rst_n),
    .mcu_cs_ni    (mcu_cs_ni),
    .mcu_rd_ni    (mcu_rd_ni),
    .mcu_wr_ni    (mcu_wr_ni),
    .mcu_addr_i   (mcu_addr_i),
    .mcu_data_i   (mcu_data_i),
    .mcu_data_o   (mcu_data_o),
    .mcu_data_oe_o(mcu_data_oe_o),
    .bus_wr_o     (bus_wr),
    .bus_rd_o     (bus_rd),
    .bus_addr_o   (bus_addr),
    .bus_wdata_o  (bus_wdata),
    .bus_rdata_i  (bus_rdata)
  );

  logic        frame_start;
  logic        ctrl_enable;
  logic        ctrl_soft_reset;
  logic        ctrl_param_hold;
  logic        params_commit;  // a frame start that takes the shadowed parameters
  logic        params_pending;
  logic [5:0]  reg_disp_min;
  logic [5:0]  reg_disp_max;
  logic [7:0]  reg_texture_min;
  logic [7:0]  reg_score_min;
  logic [7:0]  reg_ambiguity_min;
  logic [7:0]  reg_reliability_min;
  logic [1:0]  reg_output_mode;
  logic [7:0]  reg_scratch;
  logic        in_frame;
  logic        overflow_q;
  logic        sync_lost_q;
  logic        params_rejected_q;
  logic [15:0] frames_done_q;
  logic [7:0]  frame_count_lo;
  logic [7:0]  frame_count_hi_q;

  stereo_regs u_regs (
    .clk_i                   (clk_i),
    .rst_ni                  (rst_n),
    .bus_wr_i                (bus_wr),
    .bus_rd_i                (bus_rd),
    .bus_addr_i              (bus_addr),
    .bus_wdata_i             (bus_wdata),
    .bus_rdata_o             (bus_rdata),
    .commit_i                (params_commit),
    .params_pending_o        (params_pending),
    .ctrl_enable_o           (ctrl_enable),
    .ctrl_soft_reset_o       (ctrl_soft_reset),
    .ctrl_param_hold_o       (ctrl_param_hold),
    .status_in_frame_i       (in_frame),
    .status_params_pending_i (params_pending),
    .status_overflow_i       (overflow_q),
    .status_sync_lost_i      (sync_lost_q),
    .status_params_rejected_i(params_rejected_q),
    .disp_min_o              (reg_disp_min),
    .disp_max_o              (reg_disp_max),
    .texture_min_o           (reg_texture_min),
    .score_min_o             (reg_score_min),
    .ambiguity_min_o         (reg_ambiguity_min),
    .reliability_min_o       (reg_reliability_min),
    .output_mode_o           (reg_output_mode),
    .frame_count_lo_i        (frame_count_lo),
    .frame_count_hi_i        (frame_count_hi_q),
    .window_i                (8'(Window)),
    .num_units_i             (8'(NumUnits)),
    .scratch_o               (reg_scratch)
  );

  // FRAME_COUNT: reading LO latches HI from the same instant, and LO holds that instant's value
  // while the read strobe lasts, so a 16-bit read is consistent.
  logic        lo_hold_q;
  logic [7:0]  count_snap_q;
  always_ff @(posedge clk_i or negedge rst_n) begin
    if (!rst_n) begin
      lo_hold_q        <= 1'b0;
      count_snap_q     <= '0;
      frame_count_hi_q <= '0;
    end else if (bus_rd && bus_addr == STEREO_FRAME_COUNT_LO_ADDR) begin
      lo_hold_q        <= 1'b1;
      count_snap_q     <= frames_done_q[7:0];
      frame_count_hi_q <= frames_done_q[15:8];
    end else if (!mcu_data_oe_o) begin
      lo_hold_q <= 1'b0;
    end
  end
  assign frame_count_lo = lo_hold_q ? count_snap_q : frames_done_q[7:0];

  // ---- Camera input ---------------------------------------------------------------------------
  logic                el_valid;
  logic [XBits-1:0]    el_x;
  logic [YBits-1:0]    el_y;
  logic [PassBits-1:0] el_pass;
  logic                el_first_pass;
  logic                el_last_pass;
  logic                el_tag;
  logic [7:0]          el_left;
  logic [7:0]          el_right;
  logic                frame_done;
  logic                flush;
  logic                sync_lost;

  stereo_input_sync #(
    .Width (Width),
    .Height(Height),
    .Passes(Passes)
  ) u_input (
    .clk_i            (clk_i),
    .rst_ni           (rst_n),
    .enable_i         (ctrl_enable),
    .soft_reset_i     (ctrl_soft_reset),
    .cam_valid_i      (cam_valid_i),
    .cam_frame_start_i(cam_frame_start_i),
    .cam_line_start_i (cam_line_start_i),
    .cam_left_i       (cam_left_i),
    .cam_right_i      (cam_right_i),
    .cam_ready_o      (cam_ready_o),
    .el_valid_o       (el_valid),
    .el_x_o           (el_x),
    .el_y_o           (el_y),
    .el_pass_o        (el_pass),
    .el_first_pass_o  (el_first_pass),
    .el_last_pass_o   (el_last_pass),
    .el_tag_o         (el_tag),
    .el_left_o        (el_left),
    .el_right_o       (el_right),
    .frame_start_o    (frame_start),
    .frame_done_o     (frame_done),
    .flush_o          (flush),
    .in_frame_o       (in_frame),
    .sync_lost_o      (sync_lost)
  );

  // ---- The frame's parameter set ----------------------------------------------------------------
  logic [5:0] act_disp_min_q;
  logic [5:0] act_disp_max_q;
  logic [7:0] act_texture_min_q;
  logic [7:0] act_score_min_q;
  logic [7:0] act_ambiguity_min_q;
  logic [7:0] act_reliability_min_q;
  logic [1:0] act_output_mode_q;
  logic       params_ok;
  logic       params_take;  // the frame start takes the shadowed set: not held, and consistent
  logic [5:0] frame_disp_min;
  logic [5:0] frame_disp_max;
  logic [7:0] frame_texture_min;
  logic [7:0] frame_score_min;
  logic [7:0] frame_ambiguity_min;
  logic [7:0] frame_reliability_min;
  logic [1:0] frame_output_mode;

  // The ranges are the register map's (the 8-bit thresholds use their full range).
  function automatic logic in_range(input logic [7:0] value, input logic [7:0] lo,
                                    input logic [7:0] hi);
    in_range = value >= lo && value <= hi;
  endfunction
  assign params_ok = in_range(8'(reg_disp_min), 8'(STEREO_DISP_MIN_MIN), 8'(STEREO_DISP_MIN_MAX))
                     && in_range(8'(reg_disp_max), 8'(STEREO_DISP_MAX_MIN), 8'(STEREO_DISP_MAX_MAX))
                     && in_range(8'(reg_output_mode), 8'(STEREO_OUTPUT_MODE_MIN),
                                 8'(STEREO_OUTPUT_MODE_MAX))
                     && {1'b0, reg_disp_max} >= {1'b0, reg_disp_min} + 7'(STEREO_DISP_RANGE_MIN_GAP);
  // CTRL.PARAM_HOLD: the firmware writes a set over several bus cycles; no frame start in between
  // may take half of it.
  assign params_commit = frame_start && !ctrl_param_hold;
  assign params_take   = params_ok && !ctrl_param_hold;
  assign frame_disp_min        = params_take ? reg_disp_min : act_disp_min_q;
  assign frame_disp_max        = params_take ? reg_disp_max : act_disp_max_q;
  assign frame_texture_min     = params_take ? reg_texture_min : act_texture_min_q;
  assign frame_score_min       = params_take ? reg_score_min : act_score_min_q;
  assign frame_ambiguity_min   = params_take ? reg_ambiguity_min : act_ambiguity_min_q;
  assign frame_reliability_min = params_take ? reg_reliability_min : act_reliability_min_q;
  assign frame_output_mode     = params_take ? reg_output_mode : act_output_mode_q;

  always_ff @(posedge clk_i or negedge rst_n) begin
    if (!rst_n) begin
      act_disp_min_q        <= STEREO_DISP_MIN_RESET;
      act_disp_max_q        <= STEREO_DISP_MAX_RESET;
      act_texture_min_q     <= STEREO_TEXTURE_MIN_RESET;
      act_score_min_q       <= STEREO_SCORE_MIN_RESET;
      act_ambiguity_min_q   <= STEREO_AMBIGUITY_MIN_RESET;
      act_reliability_min_q <= STEREO_RELIABILITY_MIN_RESET;
      act_output_mode_q     <= STEREO_OUTPUT_MODE_RESET;
    end else if (frame_start) begin
      act_disp_min_q        <= frame_disp_min;
      act_disp_max_q        <= frame_disp_max;
      act_texture_min_q     <= frame_texture_min;
      act_score_min_q       <= frame_score_min;
      act_ambiguity_min_q   <= frame_ambiguity_min;
      act_reliability_min_q <= frame_reliability_min;
      act_output_mode_q     <= frame_output_mode;
    end
  end

  // ---- Status and counters ----------------------------------------------------------------------
  logic        formatter_overflow;
  logic [15:0] frames_started_q;
  logic [6:0]  status_byte;

  always_ff @(posedge clk_i or negedge rst_n) begin
    if (!rst_n) begin
      overflow_q        <= 1'b0;
      sync_lost_q       <= 1'b0;
      params_rejected_q <= 1'b0;
      frames_done_q     <= '0;
      frames_started_q  <= '0;
    end else begin
      if (ctrl_soft_reset) begin
        overflow_q        <= 1'b0;
        sync_lost_q       <= 1'b0;
        params_rejected_q <= 1'b0;
      end else begin
        if (formatter_overflow) overflow_q <= 1'b1;
        if (sync_lost) sync_lost_q <= 1'b1;
        if (params_commit && !params_ok) params_rejected_q <= 1'b1;
      end
      if (frame_done) frames_done_q <= frames_done_q + 16'd1;
      if (frame_start) frames_started_q <= frames_started_q + 16'd1;
    end
  end

  // STATUS as the register reads it, for the frame header.
  assign status_byte = 7'({params_rejected_q, sync_lost_q, overflow_q, params_pending, in_frame});

  // ---- Datapath -----------------------------------------------------------------------------
  logic                  result_valid;
  logic [ResultBits-1:0] result;

  stereo_core #(
    .Width   (Width),
    .Height  (Height),
    .Window  (Window),
    .NumUnits(NumUnits),
    .LutFile (LutFile)
  ) u_core (
    .clk_i            (clk_i),
    .rst_ni           (rst_n),
    .flush_i          (flush),
    .el_valid_i       (el_valid),
    .el_x_i           (el_x),
    .el_y_i           (el_y),
    .el_pass_i        (el_pass),
    .el_first_pass_i  (el_first_pass),
    .el_last_pass_i   (el_last_pass),
    .el_tag_i         (el_tag),
    .el_left_i        (el_left),
    .el_right_i       (el_right),
    .params_write_i   (frame_start),
    .mode_i           (frame_output_mode),
    .disp_min_i       (DB'(frame_disp_min)),
    .disp_max_i       (DB'(frame_disp_max)),
    .texture_min_i    (frame_texture_min),
    .score_min_i      (frame_score_min),
    .ambiguity_min_i  (frame_ambiguity_min),
    .reliability_min_i(frame_reliability_min),
    .result_valid_o   (result_valid),
    .result_o         (result)
  );

  // ---- Video output ---------------------------------------------------------------------------
  logic formatter_busy;

  stereo_bt656_formatter #(
    .Width    (Width),
    .Height   (Height),
    .Window   (Window),
    .FifoDepth(FifoDepth)
  ) u_formatter (
    .clk_i            (clk_i),
    .rst_ni           (rst_n),
    .flush_i          (flush),
    .frame_start_i    (frame_start),
    .frame_number_i   (frames_started_q),
    .status_i         (status_byte),
    .mode_i           (frame_output_mode),
    .disp_min_i       (frame_disp_min),
    .disp_max_i       (frame_disp_max),
    .texture_min_i    (frame_texture_min),
    .score_min_i      (frame_score_min),
    .ambiguity_min_i  (frame_ambiguity_min),
    .reliability_min_i(frame_reliability_min),
    .result_valid_i   (result_valid),
    .result_i         (result),
    .video_valid_o    (video_valid_o),
    .video_data_o     (video_data_o),
    .overflow_o       (formatter_overflow),
    .busy_o           (formatter_busy)
  );

  // SCRATCH is only for bus tests; the formatter's busy flag is for debug probes.
  logic unused_engine;
  assign unused_engine = ^{reg_scratch, formatter_busy};
endmodule
