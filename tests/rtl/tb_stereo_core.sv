// SPDX-License-Identifier: Apache-2.0
// Test top: the camera input and the datapath without the bus and video output, so that the
// core's results can be checked pixel by pixel against the model. The parameters are ports,
// latched into the core's bank with each frame's first element.
module tb_stereo_core #(
  parameter integer Width = 64,
  parameter integer Height = 24,
  parameter integer Window = 9,
  parameter integer NumUnits = 64
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        enable_i,
  input  logic        soft_reset_i,
  input  logic        cam_valid_i,
  input  logic        cam_frame_start_i,
  input  logic        cam_line_start_i,
  input  logic [7:0]  cam_left_i,
  input  logic [7:0]  cam_right_i,
  output logic        cam_ready_o,
  input  logic [1:0]  mode_i,
  input  logic [5:0]  disp_offset_i,
  input  logic [5:0]  disp_min_i,
  input  logic [5:0]  disp_max_i,
  input  logic [7:0]  uniqueness_i,
  input  logic [5:0]  lr_max_diff_i,
  input  logic [7:0]  reliability_min_i,
  output logic        frame_start_o,
  output logic        flush_o,
  output logic        sync_lost_o,
  output logic        in_frame_o,
  output logic        result_valid_o,
  output logic [25:0] result_o
);
  localparam integer Passes = 1;
  localparam integer PassBits = 1;
  localparam integer XBits = $clog2(Width + 1);
  localparam integer YBits = $clog2(Height);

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

  stereo_input_sync #(
    .Width (Width),
    .Height(Height),
    .Passes(Passes)
  ) u_input (
    .clk_i            (clk_i),
    .rst_ni           (rst_ni),
    .enable_i         (enable_i),
    .soft_reset_i     (soft_reset_i),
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
    .frame_start_o    (frame_start_o),
    .frame_done_o     (frame_done),
    .flush_o          (flush_o),
    .in_frame_o       (in_frame_o),
    .sync_lost_o      (sync_lost_o)
  );

  stereo_core #(
    .Width   (Width),
    .Height  (Height),
    .Window  (Window),
    .NumUnits(NumUnits)
  ) u_core (
    .clk_i            (clk_i),
    .rst_ni           (rst_ni),
    .flush_i          (flush_o),
    .el_valid_i       (el_valid),
    .el_x_i           (el_x),
    .el_y_i           (el_y),
    .el_tag_i         (el_tag),
    .el_left_i        (el_left),
    .el_right_i       (el_right),
    .params_write_i   (frame_start_o),
    .mode_i           (mode_i),
    .disp_offset_i    (disp_offset_i),
    .disp_min_i       (disp_min_i),
    .disp_max_i       (disp_max_i),
    .uniqueness_i     (uniqueness_i),
    .lr_max_diff_i    (lr_max_diff_i),
    .reliability_min_i(reliability_min_i),
    .result_valid_o   (result_valid_o),
    .result_o         (result_o)
  );

  logic unused_tb;
  assign unused_tb = ^{frame_done, el_pass, el_first_pass, el_last_pass};
endmodule
