// SPDX-License-Identifier: Apache-2.0
// The stereo engine's datapath: from the input pixels (raster order, one element each) to one
// result per pixel, bit for bit hls::compute_disparity (hls_cpp/README.md).
//
//   stage 0    element in; right pixel delayed by DISP_OFFSET; census line RAMs read
//   stage 3    census codes of the centre (x - 3, y - 3), both cameras; into the code line delay
//   stage 4    codes of the entering row and of the row leaving the window (Window rows up);
//              the right codes of the last 64 columns (both rows) feed the cost units
//   stage 6    window costs C(x - q, y - q, DISP_OFFSET + u) of the 64 units
//   stage 7    costs outside the pixel's range (d < lo, d > last_d, or no window) set to NONE
//   stage 13   best, neighbours, second (stereo_min_search, 6 edges: two tree levels a clock);
//              a step of the left-right check
//   stage 14   the entry that waited 64 steps, with the right view's best at its match
//   stage 16   stereo_pixel_finish; stage 17 the result register
// A result leaves for every pixel of a mode-1 frame (its left luma) and for every computed
// pixel of a mode-0 frame (centres q .. size-q-1, q = 3 + Window/2, i.e. input rows and
// columns 2q .. end), in raster order, 64 steps after its element reached stage 13; mode-2
// frames produce none. Steps are the elements at stage 13 and, after a frame's last pixel, drain
// steps on idle clocks (64 in all), so a frame's results end at most 64 clocks after its last
// element arrives and the camera is never held. The frame's parameters are written into the
// bank of its tag with its first element (params_write_i) and read by its elements later, so a
// frame never mixes parameters even while the previous frame's last pixels are in flight.
// flush_i (with the first element after an abandoned frame, if any) drops every element older
// than the one entering this clock. Only the 64-unit engine exists (NumUnits = 64).
module stereo_core (
  clk_i,
  rst_ni,
  flush_i,
  el_valid_i,
  el_x_i,
  el_y_i,
  el_tag_i,
  el_left_i,
  el_right_i,
  params_write_i,
  mode_i,
  disp_offset_i,
  disp_min_i,
  disp_max_i,
  uniqueness_i,
  lr_max_diff_i,
  reliability_min_i,
  result_valid_o,
  result_o
);
`include "stereo_fixed_point.vh"
  parameter integer Width = 352;
  parameter integer Height = 288;
  parameter integer Window = 9;
  parameter integer NumUnits = 64;
  localparam integer A = Window / 2;
  localparam integer Q = STEREO_CENSUS_RADIUS + A;
  localparam integer Units = STEREO_MAX_DISPARITIES;
  localparam integer UB = $clog2(Units);
  localparam integer XBits = $clog2(Width + 1);
  localparam integer YBits = $clog2(Height);
  localparam integer XAddrBits = $clog2(Width);
  localparam integer CB = STEREO_CENSUS_BITS;
  localparam integer CostBits = STEREO_COST_BITS;
  localparam integer DB = STEREO_DISP_BITS;
  localparam integer LB = DB + 1;
  localparam integer OutBits = STEREO_DISP_BITS + STEREO_SUBPIXEL_BITS;
  localparam integer ResultBits = OutBits + 16;
  localparam logic [CostBits-1:0] None = CostBits'(STEREO_COST_NONE);

  input  logic                  clk_i;
  input  logic                  rst_ni;
  input  logic                  flush_i;
  input  logic                  el_valid_i;
  input  logic [XBits-1:0]      el_x_i;
  input  logic [YBits-1:0]      el_y_i;
  input  logic                  el_tag_i;
  input  logic [7:0]            el_left_i;
  input  logic [7:0]            el_right_i;
  input  logic                  params_write_i;
  input  logic [1:0]            mode_i;
  input  logic [DB-1:0]         disp_offset_i;
  input  logic [DB-1:0]         disp_min_i;
  input  logic [DB-1:0]         disp_max_i;
  input  logic [7:0]            uniqueness_i;
  input  logic [DB-1:0]         lr_max_diff_i;
  input  logic [7:0]            reliability_min_i;
  output logic                  result_valid_o;
  output logic [ResultBits-1:0] result_o;

  // The left-right chain and the unit taps assume one unit per level of the 64 searched.
  if (NumUnits != Units) begin : g_units_check
    $error("stereo_core: NumUnits must be %0d (one unit per searched level)", Units);
  end
  if (Width < 2 * Q + 3 || Height < 2 * Q + 1) begin : g_size_check
    $error("stereo_core: the image is smaller than the window of census codes reads");
  end

  // ---- Parameter banks, one per frame tag -------------------------------------------------------
  logic [1:0]    bank_mode_q            [2];
  logic [DB-1:0] bank_disp_offset_q     [2];
  logic [DB-1:0] bank_disp_min_q        [2];
  logic [DB-1:0] bank_disp_max_q        [2];
  logic [7:0]    bank_uniqueness_q      [2];
  logic [DB-1:0] bank_lr_max_diff_q     [2];
  logic [7:0]    bank_reliability_min_q [2];

  always_ff @(posedge clk_i) begin
    if (params_write_i) begin
      bank_mode_q[el_tag_i]            <= mode_i;
      bank_disp_offset_q[el_tag_i]     <= disp_offset_i;
      bank_disp_min_q[el_tag_i]        <= disp_min_i;
      bank_disp_max_q[el_tag_i]        <= disp_max_i;
      bank_uniqueness_q[el_tag_i]      <= uniqueness_i;
      bank_lr_max_diff_q[el_tag_i]     <= lr_max_diff_i;
      bank_reliability_min_q[el_tag_i] <= reliability_min_i;
    end
  end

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
  // A frame's set is legal (stereo_param_set takes only such sets): the register map's output
  // modes, and at least 3 levels searched (DISP_MAX >= DISP_MIN + 2).
  a_mode_legal: assert property (@(posedge clk_i) disable iff (!checks_on_q)
                                !params_write_i || mode_i != 2'd3);
  a_range_legal: assert property (@(posedge clk_i) disable iff (!checks_on_q)
      !params_write_i || {1'b0, disp_max_i} >= {1'b0, disp_min_i} + (DB + 1)'(2));
`endif

  // ---- Element record through stages 1 .. 9 ---------------------------------------------------
  // x, y (to stage 4), frame tag, "computed" (a window centre), "the frame's last pixel", luma.
  localparam integer MinSearchLatency = 6;  // stereo_min_search's Latency
  localparam integer Stages = 7 + MinSearchLatency;  // the last: the left-right check's step
  logic [Stages:1]  st_valid_q;
  logic [XBits-1:0] st_x_q        [1:Stages];
  logic [YBits-1:0] st_y_q        [1:4];
  logic [Stages:1]  st_tag_q;
  logic [Stages:1]  st_computed_q;
  logic [Stages:1]  st_last_q;
  logic [7:0]       st_left_q     [1:Stages];

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      st_valid_q <= '0;
    end else begin
      st_valid_q[1] <= el_valid_i;  // the element entering now is never flushed
      for (int s = 2; s <= Stages; s++) st_valid_q[s] <= st_valid_q[s-1] && !flush_i;
    end
  end

  always_ff @(posedge clk_i) begin
    st_x_q[1]        <= el_x_i;
    st_y_q[1]        <= el_y_i;
    st_tag_q[1]      <= el_tag_i;
    st_computed_q[1] <= el_x_i >= XBits'(2 * Q) && el_y_i >= YBits'(2 * Q);
    st_last_q[1]     <= el_x_i == XBits'(Width - 1) && el_y_i == YBits'(Height - 1);
    st_left_q[1]     <= el_left_i;
    for (int s = 2; s <= Stages; s++) begin
      st_x_q[s]        <= st_x_q[s-1];
      st_tag_q[s]      <= st_tag_q[s-1];
      st_computed_q[s] <= st_computed_q[s-1];
      st_last_q[s]     <= st_last_q[s-1];
      st_left_q[s]     <= st_left_q[s-1];
    end
    for (int s = 2; s <= 4; s++) st_y_q[s] <= st_y_q[s-1];
  end

  // ---- Stage 0: the right stream delayed by DISP_OFFSET elements ------------------------------
  // Unit u then compares left column x with right column x - DISP_OFFSET - u. The first
  // elements of a frame read the previous frame's pixels: columns no used cost reaches.
  logic [DB-1:0] offset0;
  logic [7:0]    right_dly_q [Units-1];
  logic [7:0]    right0;

  assign offset0 = params_write_i ? disp_offset_i : bank_disp_offset_q[el_tag_i];
  assign right0 = (offset0 == '0) ? el_right_i : right_dly_q[offset0 - DB'(1)];

  always_ff @(posedge clk_i) begin
    if (el_valid_i) begin
      right_dly_q[0] <= el_right_i;
      for (int k = 1; k < Units - 1; k++) right_dly_q[k] <= right_dly_q[k-1];
    end
  end

  // ---- Stages 0 .. 3: census codes ----------------------------------------------------------
  logic [CB-1:0] code_l3;
  logic [CB-1:0] code_r3;

  stereo_census #(
    .Width(Width)
  ) u_census_left (
    .clk_i  (clk_i),
    .rst_ni (rst_ni),
    .valid_i(el_valid_i),
    .x_i    (XAddrBits'(el_x_i)),
    .pix_i  (el_left_i),
    .code_o (code_l3)
  );

  stereo_census #(
    .Width(Width)
  ) u_census_right (
    .clk_i  (clk_i),
    .rst_ni (rst_ni),
    .valid_i(el_valid_i),
    .x_i    (XAddrBits'(el_x_i)),
    .pix_i  (right0),
    .code_o (code_r3)
  );

  // ---- Stage 3 .. 4: the codes of the row leaving the window ----------------------------------
  logic [2*CB-1:0] leaving4;
  logic [CB-1:0]   code_l4_q;
  logic [CB-1:0]   code_r4_q;

  stereo_line_delay #(
    .Width(Width),
    .Lines(Window),
    .Bits (2 * CB)
  ) u_code_delay (
    .clk_i  (clk_i),
    .rst_ni (rst_ni),
    .valid_i(st_valid_q[3]),
    .in_i   ({code_l3, code_r3}),
    .out_o  (leaving4)
  );

  always_ff @(posedge clk_i) begin
    code_l4_q <= code_l3;
    code_r4_q <= code_r3;
  end

  // ---- Stage 4: right codes of the last Units columns, entering and leaving rows --------------
  // view[u] = code R'(x - u) for the element at stage 4 (R' the delayed right stream).
  logic [CB-1:0] r_in_hist_q  [Units-1];
  logic [CB-1:0] r_out_hist_q [Units-1];
  logic [CB-1:0] r_in_view    [Units];
  logic [CB-1:0] r_out_view   [Units];

  always_comb begin
    r_in_view[0]  = code_r4_q;
    r_out_view[0] = leaving4[CB-1:0];
    for (int k = 1; k < Units; k++) begin
      r_in_view[k]  = r_in_hist_q[k-1];
      r_out_view[k] = r_out_hist_q[k-1];
    end
  end

  always_ff @(posedge clk_i) begin
    if (st_valid_q[4]) begin
      for (int k = 0; k < Units - 1; k++) begin
        r_in_hist_q[k]  <= r_in_view[k];
        r_out_hist_q[k] <= r_out_view[k];
      end
    end
  end

  // ---- Stages 4 .. 6: cost units ----------------------------------------------------------------
  logic                      col_reset4;
  logic                      leave4;
  logic                      box_reset4;
  logic                      box_full4;
  logic [Units*CostBits-1:0] costs6;

  assign col_reset4 = st_y_q[4] == '0;
  assign leave4     = st_y_q[4] >= YBits'(Window);
  assign box_reset4 = st_x_q[4] == '0;
  assign box_full4  = st_x_q[4] >= XBits'(Window);

  for (genvar u = 0; u < Units; u++) begin : g_unit
    stereo_cost_unit #(
      .Width (Width),
      .Window(Window)
    ) u_cost (
      .clk_i      (clk_i),
      .rst_ni     (rst_ni),
      .valid_i    (st_valid_q[4]),
      .x_i        (XAddrBits'(st_x_q[4])),
      .col_reset_i(col_reset4),
      .leave_i    (leave4),
      .box_reset_i(box_reset4),
      .box_full_i (box_full4),
      .l_in_i     (code_l4_q),
      .r_in_i     (r_in_view[u]),
      .l_out_i    (leaving4[2*CB-1:CB]),
      .r_out_i    (r_out_view[u]),
      .cost_o     (costs6[u*CostBits+:CostBits])
    );
  end

  // ---- Stage 6: the pixel's searched range ----------------------------------------------------
  // Unit u is searched when lo <= DISP_OFFSET + u <= last_d = min(hi, x - 2q) (x: input column).
  logic [DB-1:0]             offset6;
  logic [DB-1:0]             min6;
  logic [DB-1:0]             max6;
  logic [Units*CostBits-1:0] masked7_q;
  logic [LB-1:0]             last_d7_q;

  assign offset6 = bank_disp_offset_q[st_tag_q[6]];
  assign min6    = bank_disp_min_q[st_tag_q[6]];
  assign max6    = bank_disp_max_q[st_tag_q[6]];

  logic [Units*CostBits-1:0] masked6;
  logic [LB-1:0]             last_d6;
  logic [XBits:0]            reach6;  // x - 2q - DISP_OFFSET: the largest unit with a right window
  logic [XBits:0]            right6;  // x - 2q: the largest level with a right window
  logic [LB-1:0]             hi6;

  always_comb begin
    hi6     = LB'(offset6) + LB'(max6);
    right6  = {1'b0, st_x_q[6]} - (XBits + 1)'(2 * Q);
    reach6  = right6 - (XBits + 1)'(offset6);
    masked6 = {Units{None}};
    for (int u = 0; u < Units; u++) begin
      if (st_computed_q[6] && DB'(u) >= min6 && DB'(u) <= max6 && !reach6[XBits]
          && (XBits + 1)'(u) <= reach6)
        masked6[u*CostBits+:CostBits] = costs6[u*CostBits+:CostBits];
    end
    last_d6 = (right6 >= (XBits + 1)'(hi6)) ? hi6 : LB'(right6);
  end

  always_ff @(posedge clk_i) begin
    masked7_q <= masked6;
    last_d7_q <= last_d6;
  end

  // ---- Stages 7 .. 13: minimum search -----------------------------------------------------------
  logic                      ms_valid;
  logic [CostBits-1:0]       ms_best;
  logic [UB-1:0]             ms_best_u;
  logic [CostBits-1:0]       ms_minus;
  logic [CostBits-1:0]       ms_plus;
  logic [CostBits-1:0]       ms_second;
  logic [Units*CostBits-1:0] ms_costs;
  logic [LB-1:0]             ms_last_d;

  stereo_min_search #(
    .NumUnits(Units),
    .UserBits(LB)
  ) u_min_search (
    .clk_i   (clk_i),
    .rst_ni  (rst_ni),
    .flush_i (flush_i),
    .valid_i (st_valid_q[7]),
    .costs_i (masked7_q),
    .user_i  (last_d7_q),
    .valid_o (ms_valid),
    .best_o  (ms_best),
    .best_u_o(ms_best_u),
    .minus_o (ms_minus),
    .plus_o  (ms_plus),
    .second_o(ms_second),
    .costs_o (ms_costs),
    .user_o  (ms_last_d)
  );

  // ---- Stage 13: left-right check steps ---------------------------------------------------------
  logic [6:0] drain_q;
  logic       step_lr;
  logic [1:0] mode_lr;
  logic       entry_lr;

  assign step_lr  = st_valid_q[Stages] || drain_q != '0;
  assign mode_lr  = bank_mode_q[st_tag_q[Stages]];
  assign entry_lr = st_valid_q[Stages]
                    && (mode_lr == 2'd1 || (mode_lr == 2'd0 && st_computed_q[Stages]));

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) drain_q <= '0;
    else if (flush_i) drain_q <= '0;
    else if (st_valid_q[Stages] && st_last_q[Stages]) drain_q <= 7'(Units);
    else if (step_lr && drain_q != '0) drain_q <= drain_q - 7'd1;
  end

  // The entry: tag, luma mode, luma, the search and last_d.
  localparam integer EntryBits = 1 + 1 + 8 + 4 * CostBits + LB;
  logic                      lr_valid;
  logic [UB-1:0]             lr_right_u;
  logic [EntryBits-1:0]      lr_entry;
  logic [UB-1:0]             lr_best_u;
  logic [Units*CostBits-1:0] lr_costs;

  assign lr_costs = st_valid_q[Stages] ? ms_costs : {Units{None}};

  stereo_lr_check #(
    .NumUnits(Units),
    .DataBits(EntryBits + UB)
  ) u_lr_check (
    .clk_i        (clk_i),
    .rst_ni       (rst_ni),
    .flush_i      (flush_i),
    .step_i       (step_lr),
    .costs_i      (lr_costs),
    .in_valid_i   (entry_lr),
    .in_best_u_i  (ms_best_u),
    .in_data_i    ({st_tag_q[Stages], mode_lr == 2'd1, st_left_q[Stages], ms_best, ms_minus,
                    ms_plus, ms_second, ms_last_d, ms_best_u}),
    .out_valid_o  (lr_valid),
    .out_right_u_o(lr_right_u),
    .out_data_o   ({lr_entry, lr_best_u})
  );

  // ---- Stage 14: per-pixel stage ----------------------------------------------------------------
  logic                pf_tag;
  logic                pf_luma;
  logic [7:0]          pf_left;
  logic [CostBits-1:0] pf_best;
  logic [CostBits-1:0] pf_minus;
  logic [CostBits-1:0] pf_plus;
  logic [CostBits-1:0] pf_second;
  logic [LB-1:0]       pf_last_d;
  logic [DB-1:0]       pf_offset;
  assign {pf_tag, pf_luma, pf_left, pf_best, pf_minus, pf_plus, pf_second, pf_last_d} = lr_entry;
  assign pf_offset = bank_disp_offset_q[pf_tag];

  logic               fin_valid;
  logic [OutBits-1:0] fin_disparity16;
  logic [7:0]         fin_reliability;
  logic [7:0]         fin_flags;
  logic [8:0]         fin_user;

  stereo_pixel_finish #(
    .UserBits(9)
  ) u_finish (
    .clk_i            (clk_i),
    .rst_ni           (rst_ni),
    .flush_i          (flush_i),
    .valid_i          (lr_valid),
    .user_i           ({pf_luma, pf_left}),
    .best_i           (pf_best),
    .minus_i          (pf_minus),
    .plus_i           (pf_plus),
    .second_i         (pf_second),
    .best_d_i         (LB'(pf_offset) + LB'(lr_best_u)),
    .last_d_i         (pf_last_d),
    .right_best_d_i   (LB'(pf_offset) + LB'(lr_right_u)),
    .disp_offset_i    (pf_offset),
    .disp_min_i       (bank_disp_min_q[pf_tag]),
    .disp_max_i       (bank_disp_max_q[pf_tag]),
    .uniqueness_i     (bank_uniqueness_q[pf_tag]),
    .lr_max_diff_i    (bank_lr_max_diff_q[pf_tag]),
    .reliability_min_i(bank_reliability_min_q[pf_tag]),
    .valid_o          (fin_valid),
    .disparity16_o    (fin_disparity16),
    .reliability_o    (fin_reliability),
    .flags_o          (fin_flags),
    .user_o           (fin_user)
  );

  // ---- Result ---------------------------------------------------------------------------------
  logic                  result_valid_q;
  logic [ResultBits-1:0] result_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) result_valid_q <= 1'b0;
    else result_valid_q <= fin_valid && !flush_i;
  end

  always_ff @(posedge clk_i) begin
    result_q <= fin_user[8] ? ResultBits'(fin_user[7:0])
                            : {fin_disparity16, fin_reliability, fin_flags};
  end

  // Stage valids that nothing but the next stage needs.
  logic unused_stage;
  assign unused_stage = ^{st_valid_q[2], ms_valid};

  // The registered result is older than any element entering with flush_i: dropped too (the
  // formatter keeps a result that comes with its flush, as the new frame's).
  assign result_valid_o = result_valid_q && !flush_i;
  assign result_o       = result_q;
endmodule
