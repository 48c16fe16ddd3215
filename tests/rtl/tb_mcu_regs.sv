// SPDX-License-Identifier: Apache-2.0
// Testbench top of tests/rtl/test_mcu_regs: the 8051 bus interface and the generated register
// block connected as in the engine, with the register bus between them and every field port
// brought out. The field ports follow regmap/stereo_regs.toml (the test checks that each field
// of the map has its port here).
module tb_mcu_regs (
  input  logic       clk_i,
  input  logic       rst_ni,
  // the 8051's bus
  input  logic       mcu_cs_ni,
  input  logic       mcu_rd_ni,
  input  logic       mcu_wr_ni,
  input  logic [7:0] mcu_addr_i,
  input  logic [7:0] mcu_data_i,
  output logic [7:0] mcu_data_o,
  output logic       mcu_data_oe_o,
  // the register bus, observed
  output logic       bus_wr_o,
  output logic       bus_rd_o,
  output logic [7:0] bus_addr_o,
  output logic [7:0] bus_wdata_o,
  output logic [7:0] bus_rdata_o,
  // stereo_regs
  input  logic       commit_i,
  output logic       params_pending_o,
  output logic       ctrl_enable_o,
  output logic       ctrl_soft_reset_o,
  output logic       ctrl_param_hold_o,
  input  logic       status_in_frame_i,
  input  logic       status_params_pending_i,
  input  logic       status_overflow_i,
  input  logic       status_sync_lost_i,
  input  logic       status_params_rejected_i,
  output logic [5:0] disp_min_o,
  output logic [5:0] disp_max_o,
  output logic [5:0] disp_offset_o,
  output logic [7:0] uniqueness_o,
  output logic [5:0] lr_max_diff_o,
  output logic [7:0] reliability_min_o,
  output logic [1:0] output_mode_o,
  input  logic [7:0] frame_count_lo_i,
  input  logic [7:0] frame_count_hi_i,
  input  logic [7:0] window_i,
  input  logic [7:0] num_units_i,
  output logic [7:0] scratch_o,
  output logic       rect_ctrl_enable_o,
  output logic       map_ctrl_swap_o,
  input  logic       rect_status_swap_pending_i,
  input  logic       rect_status_active_map_i,
  input  logic [7:0] rect_band_rows_i,
  output logic [7:0] map_addr_lo_o,
  output logic [4:0] map_addr_hi_o,
  output logic [7:0] map_data_o
);
  // tests/rtl/CMakeLists.txt gives every testbench -GLutFile (for the rsqrt table); unused here.
  // verilator lint_off UNUSEDPARAM
  parameter LutFile = "";
  // verilator lint_on UNUSEDPARAM

  stereo_mcu_bus u_mcu_bus (
    .clk_i        (clk_i),
    .rst_ni       (rst_ni),
    .mcu_cs_ni    (mcu_cs_ni),
    .mcu_rd_ni    (mcu_rd_ni),
    .mcu_wr_ni    (mcu_wr_ni),
    .mcu_addr_i   (mcu_addr_i),
    .mcu_data_i   (mcu_data_i),
    .mcu_data_o   (mcu_data_o),
    .mcu_data_oe_o(mcu_data_oe_o),
    .bus_wr_o     (bus_wr_o),
    .bus_rd_o     (bus_rd_o),
    .bus_addr_o   (bus_addr_o),
    .bus_wdata_o  (bus_wdata_o),
    .bus_rdata_i  (bus_rdata_o)
  );

  stereo_regs u_regs (
    .clk_i                   (clk_i),
    .rst_ni                  (rst_ni),
    .bus_wr_i                (bus_wr_o),
    .bus_rd_i                (bus_rd_o),
    .bus_addr_i              (bus_addr_o),
    .bus_wdata_i             (bus_wdata_o),
    .bus_rdata_o             (bus_rdata_o),
    .commit_i                (commit_i),
    .params_pending_o        (params_pending_o),
    .ctrl_enable_o           (ctrl_enable_o),
    .ctrl_soft_reset_o       (ctrl_soft_reset_o),
    .ctrl_param_hold_o       (ctrl_param_hold_o),
    .status_in_frame_i       (status_in_frame_i),
    .status_params_pending_i (status_params_pending_i),
    .status_overflow_i       (status_overflow_i),
    .status_sync_lost_i      (status_sync_lost_i),
    .status_params_rejected_i(status_params_rejected_i),
    .disp_min_o              (disp_min_o),
    .disp_max_o              (disp_max_o),
    .disp_offset_o           (disp_offset_o),
    .uniqueness_o            (uniqueness_o),
    .lr_max_diff_o           (lr_max_diff_o),
    .reliability_min_o       (reliability_min_o),
    .output_mode_o           (output_mode_o),
    .frame_count_lo_i        (frame_count_lo_i),
    .frame_count_hi_i        (frame_count_hi_i),
    .window_i                (window_i),
    .num_units_i             (num_units_i),
    .scratch_o               (scratch_o),
    .rect_ctrl_enable_o        (rect_ctrl_enable_o),
    .map_ctrl_swap_o           (map_ctrl_swap_o),
    .rect_status_swap_pending_i(rect_status_swap_pending_i),
    .rect_status_active_map_i  (rect_status_active_map_i),
    .rect_band_rows_i          (rect_band_rows_i),
    .map_addr_lo_o             (map_addr_lo_o),
    .map_addr_hi_o             (map_addr_hi_o),
    .map_data_o                (map_data_o)
  );

endmodule
