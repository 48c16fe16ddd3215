// SPDX-License-Identifier: Apache-2.0
// The stereo FPGA: camera input, block-matching datapath, register block on the
// microcontroller bus, and the BT.656-style video output (docs/video-format.md).
//
//   cam_*   -> stereo_rectifier -> stereo_input_sync -> stereo_core -> stereo_bt656_formatter
//           -> video_*
//   mcu_*  <-> stereo_mcu_bus <-> stereo_regs (generated from regmap/stereo_regs.toml)
//                             \-> the rectifier's map RAM (MAP_ADDR_LO/HI, MAP_DATA)
//
// Shadowed parameters: the register block holds what the microcontroller wrote; at each frame
// start the set is checked (every field in its range, DISP_MAX >= DISP_MIN + 2, DISP_OFFSET +
// DISP_MIN <= Width - 2 q - 3 with q = 3 + Window / 2, as hls::EngineParams::check) and becomes
// the frame's set, or, if inconsistent, the previous set stays and STATUS.PARAMS_REJECTED is
// set. The core keeps one set per frame tag, so a write in mid-frame never reaches that frame.
// The frame start is the camera's: the first pixel the rectifier takes (a rectified frame
// reaches the matcher reach + 1 rows later; its set waits in stereo_param_set meanwhile).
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
  parameter integer Window = 9;
  parameter integer NumUnits = 64;
  parameter integer FifoDepth = 4096;
  parameter integer BandRows = STEREO_RECT_DEFAULT_BAND_ROWS;  // the rectifier's line buffers
  localparam integer Passes = 1;  // NumUnits = 64 only (stereo_core checks it)
  localparam integer PassBits = 1;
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
  logic [5:0]  reg_disp_offset;
  logic [7:0]  reg_uniqueness;
  logic [5:0]  reg_lr_max_diff;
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
  logic        reg_rect_enable;
  logic        map_swap;
  logic        map_swap_pending;
  logic        map_active;
  logic [7:0]  reg_map_addr_lo;
  logic [4:0]  reg_map_addr_hi;
  logic [7:0]  reg_map_data;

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
    .disp_offset_o           (reg_disp_offset),
    .uniqueness_o            (reg_uniqueness),
    .lr_max_diff_o           (reg_lr_max_diff),
    .reliability_min_o       (reg_reliability_min),
    .output_mode_o           (reg_output_mode),
    .frame_count_lo_i        (frame_count_lo),
    .frame_count_hi_i        (frame_count_hi_q),
    .window_i                (8'(Window)),
    .num_units_i             (8'(NumUnits)),
    .scratch_o               (reg_scratch),
    .rect_ctrl_enable_o        (reg_rect_enable),
    .map_ctrl_swap_o           (map_swap),
    .rect_status_swap_pending_i(map_swap_pending),
    .rect_status_active_map_i  (map_active),
    .rect_band_rows_i          (8'(BandRows)),
    .map_addr_lo_o             (reg_map_addr_lo),
    .map_addr_hi_o             (reg_map_addr_hi),
    .map_data_o                (reg_map_data)
  );

  // The map pointer: a write to MAP_ADDR_LO or _HI sets it to the address both now hold (the
  // byte being written and the other register), each MAP_DATA write stores its byte there (in
  // the buffer not active) and advances it. As board::FpgaRegisters does.
  logic [12:0] map_ptr_q;
  logic        map_wr;
  assign map_wr = bus_wr && bus_addr == STEREO_MAP_DATA_ADDR;
  always_ff @(posedge clk_i or negedge rst_n) begin
    if (!rst_n) begin
      map_ptr_q <= '0;
    end else if (bus_wr && bus_addr == STEREO_MAP_ADDR_LO_ADDR) begin
      map_ptr_q <= {reg_map_addr_hi, bus_wdata};
    end else if (bus_wr && bus_addr == STEREO_MAP_ADDR_HI_ADDR) begin
      map_ptr_q <= {bus_wdata[4:0], reg_map_addr_lo};
    end else if (map_wr) begin
      map_ptr_q <= map_ptr_q + 13'd1;
    end
  end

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

  // ---- Rectifier (stage 0): camera pixels in, rectified (or passed-through) pixels out ----------
  logic       rect_valid;
  logic       rect_frame_start;
  logic       rect_line_start;
  logic [7:0] rect_left;
  logic [7:0] rect_right;
  logic       rect_ready;
  logic       rect_sync_lost;
  logic       frame_rect_enable;  // the camera's frame's RECT_CTRL.ENABLE, at its first pixel
  logic       sync_in_frame;

  stereo_rectifier #(
    .Width   (Width),
    .Height  (Height),
    .BandRows(BandRows)
  ) u_rectifier (
    .clk_i             (clk_i),
    .rst_ni            (rst_n),
    .enable_i          (frame_rect_enable),
    .abandon_i         (ctrl_soft_reset),
    .cam_valid_i       (cam_valid_i),
    .cam_frame_start_i (cam_frame_start_i),
    .cam_line_start_i  (cam_line_start_i),
    .cam_left_i        (cam_left_i),
    .cam_right_i       (cam_right_i),
    .cam_ready_o       (cam_ready_o),
    .out_valid_o       (rect_valid),
    .out_frame_start_o (rect_frame_start),
    .out_line_start_o  (rect_line_start),
    .out_left_o        (rect_left),
    .out_right_o       (rect_right),
    .out_ready_i       (rect_ready),
    .map_wr_i          (map_wr),
    .map_addr_i        (map_ptr_q),
    .map_wdata_i       (bus_wdata),
    .map_swap_i        (map_swap),
    .map_swap_pending_o(map_swap_pending),
    .map_active_o      (map_active),
    .sync_lost_o       (rect_sync_lost)
  );

  stereo_input_sync #(
    .Width (Width),
    .Height(Height),
    .Passes(Passes)
  ) u_input (
    .clk_i            (clk_i),
    .rst_ni           (rst_n),
    .enable_i         (ctrl_enable),
    .soft_reset_i     (ctrl_soft_reset),
    .cam_valid_i      (rect_valid),
    .cam_frame_start_i(rect_frame_start),
    .cam_line_start_i (rect_line_start),
    .cam_left_i       (rect_left),
    .cam_right_i      (rect_right),
    .cam_ready_o      (rect_ready),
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
    .in_frame_o       (sync_in_frame),
    .sync_lost_o      (sync_lost)
  );

  // ---- The frame's parameter set ----------------------------------------------------------------
  // Taken when the camera's first pixel of a frame is (the rectifier's input), as
  // board::FpgaRegisters::frame_start; held in stereo_param_set until the frame reaches the core
  // (at once when it passes through, reach + 1 rows later when it is rectified: the rectifier
  // takes no new frame before the last one is out, so one set in waiting is enough).
  logic       cam_frame_taken;
  logic       frame_taken;  // ... while CTRL.ENABLE: the engine takes the frame
  logic       params_rejected;  // a frame start found the shadowed set inconsistent
  logic [5:0] cam_set_disp_min;
  logic [5:0] cam_set_disp_max;
  logic [5:0] cam_set_disp_offset;
  logic [7:0] cam_set_uniqueness;
  logic [5:0] cam_set_lr_max_diff;
  logic [7:0] cam_set_reliability_min;
  logic [1:0] cam_set_output_mode;
  logic [6:0] cam_set_status_q;  // STATUS as the frame started: its header's

  assign cam_frame_taken = cam_valid_i && cam_ready_o && cam_frame_start_i;
  assign frame_taken     = cam_frame_taken && ctrl_enable;

  stereo_param_set #(
    .Width (Width),
    .Window(Window)
  ) u_param_set (
    .clk_i                (clk_i),
    .rst_ni               (rst_n),
    .ctrl_enable_i        (ctrl_enable),
    .param_hold_i         (ctrl_param_hold),
    .frame_taken_i        (frame_taken),
    .reg_disp_min_i       (reg_disp_min),
    .reg_disp_max_i       (reg_disp_max),
    .reg_disp_offset_i    (reg_disp_offset),
    .reg_uniqueness_i     (reg_uniqueness),
    .reg_lr_max_diff_i    (reg_lr_max_diff),
    .reg_reliability_min_i(reg_reliability_min),
    .reg_output_mode_i    (reg_output_mode),
    .reg_rect_enable_i    (reg_rect_enable),
    .commit_o             (params_commit),
    .rejected_o           (params_rejected),
    .set_disp_min_o       (cam_set_disp_min),
    .set_disp_max_o       (cam_set_disp_max),
    .set_disp_offset_o    (cam_set_disp_offset),
    .set_uniqueness_o     (cam_set_uniqueness),
    .set_lr_max_diff_o    (cam_set_lr_max_diff),
    .set_reliability_min_o(cam_set_reliability_min),
    .set_output_mode_o    (cam_set_output_mode),
    .rect_enable_o        (frame_rect_enable)
  );

  // STATUS as the frame started, for its header.
  logic [6:0] status_byte;
  always_ff @(posedge clk_i or negedge rst_n) begin
    if (!rst_n) begin
      cam_set_status_q <= '0;
    end else if (frame_taken) begin
      // STATUS before this commit, with IN_FRAME: what the model engine puts in the header.
      cam_set_status_q <= status_byte | 7'(1);
    end
  end

  // STATUS.IN_FRAME: from the frame start on, also while a rectified frame is still filling
  // the band (before it reaches the input synchronizer).
  logic rect_filling_q;
  always_ff @(posedge clk_i or negedge rst_n) begin
    if (!rst_n) begin
      rect_filling_q <= 1'b0;
    end else if (frame_taken && frame_rect_enable) begin
      rect_filling_q <= 1'b1;
    end else if (frame_start || rect_sync_lost || ctrl_soft_reset) begin
      rect_filling_q <= 1'b0;
    end
  end
  assign in_frame = sync_in_frame || rect_filling_q;

  // ---- Status and counters ----------------------------------------------------------------------
  logic        formatter_overflow;
  logic [15:0] frames_started_q;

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
        if (sync_lost || rect_sync_lost) sync_lost_q <= 1'b1;
        if (params_rejected) params_rejected_q <= 1'b1;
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
    .NumUnits(NumUnits)
  ) u_core (
    .clk_i            (clk_i),
    .rst_ni           (rst_n),
    .flush_i          (flush),
    .el_valid_i       (el_valid),
    .el_x_i           (el_x),
    .el_y_i           (el_y),
    .el_tag_i         (el_tag),
    .el_left_i        (el_left),
    .el_right_i       (el_right),
    .params_write_i   (frame_start),
    .mode_i           (cam_set_output_mode),
    .disp_offset_i    (DB'(cam_set_disp_offset)),
    .disp_min_i       (DB'(cam_set_disp_min)),
    .disp_max_i       (DB'(cam_set_disp_max)),
    .uniqueness_i     (cam_set_uniqueness),
    .lr_max_diff_i    (DB'(cam_set_lr_max_diff)),
    .reliability_min_i(cam_set_reliability_min),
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
    .status_i         (cam_set_status_q),
    .mode_i           (cam_set_output_mode),
    .disp_min_i       (cam_set_disp_min),
    .disp_max_i       (cam_set_disp_max),
    .disp_offset_i    (cam_set_disp_offset),
    .uniqueness_i     (cam_set_uniqueness),
    .lr_max_diff_i    (cam_set_lr_max_diff),
    .reliability_min_i(cam_set_reliability_min),
    .result_valid_i   (result_valid),
    .result_i         (result),
    .video_valid_o    (video_valid_o),
    .video_data_o     (video_data_o),
    .overflow_o       (formatter_overflow),
    .busy_o           (formatter_busy)
  );

  // SCRATCH is only for bus tests; the formatter's busy flag is for debug probes; MAP_DATA's
  // stored byte is the bus's readback (the map RAM took it from bus_wdata).
  logic unused_engine;
  assign unused_engine = ^{reg_scratch, formatter_busy, reg_map_data, el_pass, el_first_pass,
                           el_last_pass};
endmodule
