// SPDX-License-Identifier: Apache-2.0
// Testbench top of tests/rtl/test_bt656_formatter*: rtl/stereo_bt656_formatter.sv with its
// parameters passed through (the ports are the formatter's).
module tb_bt656_formatter #(
  parameter integer Width     = 352,
  parameter integer Height    = 288,
  parameter integer Window    = 9,
  parameter integer FifoDepth = 2048
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        flush_i,
  input  logic        frame_start_i,
  input  logic [15:0] frame_number_i,
  input  logic [6:0]  status_i,
  input  logic [1:0]  mode_i,
  input  logic [5:0]  disp_min_i,
  input  logic [5:0]  disp_max_i,
  input  logic [5:0]  disp_offset_i,
  input  logic [7:0]  uniqueness_i,
  input  logic [5:0]  lr_max_diff_i,
  input  logic [7:0]  reliability_min_i,
  input  logic        result_valid_i,
  input  logic [25:0] result_i,
  output logic        video_valid_o,
  output logic [31:0] video_data_o,
  output logic        overflow_o,
  output logic        busy_o
);
  // tests/rtl/CMakeLists.txt gives every testbench -GLutFile (for the rsqrt table); unused here.
  // verilator lint_off UNUSEDPARAM
  parameter LutFile = "";
  // verilator lint_on UNUSEDPARAM

  stereo_bt656_formatter #(
    .Width    (Width),
    .Height   (Height),
    .Window   (Window),
    .FifoDepth(FifoDepth)
  ) u_formatter (
    .clk_i            (clk_i),
    .rst_ni           (rst_ni),
    .flush_i          (flush_i),
    .frame_start_i    (frame_start_i),
    .frame_number_i   (frame_number_i),
    .status_i         (status_i),
    .mode_i           (mode_i),
    .disp_min_i       (disp_min_i),
    .disp_max_i       (disp_max_i),
    .disp_offset_i    (disp_offset_i),
    .uniqueness_i     (uniqueness_i),
    .lr_max_diff_i    (lr_max_diff_i),
    .reliability_min_i(reliability_min_i),
    .result_valid_i   (result_valid_i),
    .result_i         (result_i),
    .video_valid_o    (video_valid_o),
    .video_data_o     (video_data_o),
    .overflow_o       (overflow_o),
    .busy_o           (busy_o)
  );
endmodule
