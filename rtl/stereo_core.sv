// The stereo engine's datapath: from the input elements (one per pass of each pixel, raster
// order) to one result per pixel, bit for bit hls::compute_disparity (hls_cpp/README.md).
//
//   stage 0   element in; line delay (the row leaving the window) and column RAMs read
//   stage 1   column sums updated (left, right, and every unit's L * R(x - d)); the entering
//             and leaving right pixels of the last 64 columns feed the units
//   stage 2   horizontal boxes
//   stage 4   window sums and variances; the right variance enters the rsqrt
//   stage 6   right normalization M_R joins the 64-deep right-window history the units tap;
//             covariance per unit
//   stage 7   range mask per unit; score multiply
//   stage 8   scores into the peak search
//   stage 8 + PeakLatency   best/second peak into stereo_pixel_finish (5 clocks)
// A result leaves for every pixel of a mode-1 frame (its left luma) and for every computed
// pixel of a mode-0 frame (rows and columns Window-1 .. end of the input, i.e. window centres
// r .. size-r-1); mode 2 frames produce none. The frame's parameters are written into the bank of
// its tag with its first element (params_write_i) and read by its elements later, so a frame
// never mixes parameters even while the previous frame's last pixels are still in flight.
// flush_i (with the first element after an abandoned frame, if any) drops every element older
// than the one entering this clock.
module stereo_core (
  clk_i,
  rst_ni,
  flush_i,
  el_valid_i,
  el_x_i,
  el_y_i,
  el_pass_i,
  el_first_pass_i,
  el_last_pass_i,
  el_tag_i,
  el_left_i,
  el_right_i,
  params_write_i,
  mode_i,
  disp_min_i,
  disp_max_i,
  texture_min_i,
  score_min_i,
  ambiguity_min_i,
  reliability_min_i,
  result_valid_o,
  result_o
);
`include "stereo_fixed_point.vh"
  parameter integer Width = 352;
  parameter integer Height = 288;
  parameter integer Window = 7;
  parameter integer NumUnits = 64;
  parameter LutFile = "stereo_rsqrt_lut.memh";
  localparam integer R = Window / 2;
  localparam integer N = Window * Window;
  localparam integer Disps = STEREO_MAX_DISPARITIES;
  localparam integer Passes = Disps / NumUnits;
  localparam integer PassBits = (Passes > 1) ? $clog2(Passes) : 1;
  localparam integer XBits = $clog2(Width + 1);
  localparam integer YBits = $clog2(Height);
  localparam integer XAddrBits = $clog2(Width);
  localparam integer UnitAddrBits = $clog2(Width * Passes);
  localparam integer SumBits = $clog2(N * 255 + 1);
  localparam integer VB = STEREO_VARIANCE_BITS;
  localparam integer SB = STEREO_SCORE_BITS;
  localparam integer DB = STEREO_DISP_BITS;
  localparam integer EB = STEREO_RSQRT_EXP_BITS;
  localparam integer OutBits = STEREO_DISP_BITS + STEREO_SUBPIXEL_BITS;
  localparam integer ResultBits = OutBits + 16;

  input  logic                  clk_i;
  input  logic                  rst_ni;
  input  logic                  flush_i;
  input  logic                  el_valid_i;
  input  logic [XBits-1:0]      el_x_i;
  input  logic [YBits-1:0]      el_y_i;
  input  logic [PassBits-1:0]   el_pass_i;
  input  logic                  el_first_pass_i;
  input  logic                  el_last_pass_i;
  input  logic                  el_tag_i;
  input  logic [7:0]            el_left_i;
  input  logic [7:0]            el_right_i;
  input  logic                  params_write_i;
  input  logic [1:0]            mode_i;
  input  logic [DB-1:0]         disp_min_i;
  input  logic [DB-1:0]         disp_max_i;
  input  logic [7:0]            texture_min_i;
  input  logic [7:0]            score_min_i;
  input  logic [7:0]            ambiguity_min_i;
  input  logic [7:0]            reliability_min_i;
  output logic                  result_valid_o;
  output logic [ResultBits-1:0] result_o;

  // ---- Parameter banks, one per frame tag -------------------------------------------------------
  logic [1:0]    bank_mode_q            [2];
  logic [DB-1:0] bank_disp_min_q        [2];
  logic [DB-1:0] bank_disp_max_q        [2];
  logic [VB-1:0] bank_texture_var_q     [2];
  logic [7:0]    bank_score_min_q       [2];
  logic [7:0]    bank_ambiguity_min_q   [2];
  logic [7:0]    bank_reliability_min_q [2];

  always_ff @(posedge clk_i) begin
    if (params_write_i) begin
      bank_mode_q[el_tag_i]            <= mode_i;
      bank_disp_min_q[el_tag_i]        <= disp_min_i;
      bank_disp_max_q[el_tag_i]        <= disp_max_i;
      // N^2 * TEXTURE_MIN^2 (< 2^30): the variance below which a window is low texture.
      bank_texture_var_q[el_tag_i]     <= VB'(VB'(N * N) * VB'(16'(texture_min_i) * 16'(texture_min_i)));
      bank_score_min_q[el_tag_i]       <= score_min_i;
      bank_ambiguity_min_q[el_tag_i]   <= ambiguity_min_i;
      bank_reliability_min_q[el_tag_i] <= reliability_min_i;
    end
  end

  // ---- Element record through stages 1 .. 8 ---------------------------------------------------
  // Per stage: x, pass, first/last pass, frame tag, "a row leaves the window" (y >= Window),
  // "window complete" (x >= Window-1 and y >= Window-1: a computed pixel), the left pixel.
  localparam integer Stages = 8;
  logic [Stages:1]      st_valid_q;
  logic [XBits-1:0]     st_x_q        [1:Stages];
  logic [PassBits-1:0]  st_pass_q     [1:Stages];
  logic [Stages:1]      st_first_q;
  logic [Stages:1]      st_last_q;
  logic [Stages:1]      st_tag_q;
  logic [Stages:1]      st_leave_ok_q;
  logic [Stages:1]      st_computed_q;
  logic [7:0]           st_left_q     [1:Stages];
  logic el_y_zero;

  assign el_y_zero = el_y_i == '0;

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
    st_pass_q[1]     <= el_pass_i;
    st_first_q[1]    <= el_first_pass_i;
    st_last_q[1]     <= el_last_pass_i;
    st_tag_q[1]      <= el_tag_i;
    st_leave_ok_q[1] <= el_y_i >= YBits'(Window);
    st_computed_q[1] <= el_x_i >= XBits'(Window - 1) && el_y_i >= YBits'(Window - 1);
    st_left_q[1]     <= el_left_i;
    for (int s = 2; s <= Stages; s++) begin
      st_x_q[s]        <= st_x_q[s-1];
      st_pass_q[s]     <= st_pass_q[s-1];
      st_first_q[s]    <= st_first_q[s-1];
      st_last_q[s]     <= st_last_q[s-1];
      st_tag_q[s]      <= st_tag_q[s-1];
      st_leave_ok_q[s] <= st_leave_ok_q[s-1];
      st_computed_q[s] <= st_computed_q[s-1];
      st_left_q[s]     <= st_left_q[s-1];
    end
  end

  // ---- Stage 0: line delay ------------------------------------------------------------------------
  logic el_pixel;  // first pass of an accepted pixel
  logic [15:0] leaving;
  assign el_pixel = el_valid_i && el_first_pass_i;

  stereo_line_delay #(
    .Width(Width),
    .Lines(Window),
    .Bits (16)
  ) u_line_delay (
    .clk_i  (clk_i),
    .rst_ni (rst_ni),
    .valid_i(el_pixel),
    .in_i   ({el_left_i, el_right_i}),
    .out_o  (leaving)
  );

  // Stage 1: the leaving row's pixels, 0 until Window rows of this frame have entered.
  logic [7:0] l_out1;
  logic [7:0] r_out1;
  logic [7:0] l_in1;
  logic [7:0] r_in1;
  logic [7:0] r_in1_q;
  assign l_out1 = st_leave_ok_q[1] ? leaving[15:8] : 8'd0;
  assign r_out1 = st_leave_ok_q[1] ? leaving[7:0] : 8'd0;
  assign l_in1  = st_left_q[1];
  assign r_in1  = r_in1_q;

  always_ff @(posedge clk_i) r_in1_q <= el_right_i;

  // ---- Window sums of both cameras (stages 0 .. 4) ----------------------------------------------
  logic [SumBits-1:0] sum_l4;
  logic [VB-1:0]      var_l4;
  logic [SumBits-1:0] sum_r4;
  logic [VB-1:0]      var_r4;
  logic               el_x_zero;
  logic               el_x_full;
  assign el_x_zero = el_x_i == '0;
  assign el_x_full = el_x_i >= XBits'(Window);

  stereo_window_sums #(
    .Width (Width),
    .Window(Window)
  ) u_sums_left (
    .clk_i     (clk_i),
    .valid_i   (el_pixel),
    .x_i       (XAddrBits'(el_x_i)),
    .y_zero_i  (el_y_zero),
    .x_zero_i  (el_x_zero),
    .x_full_i  (el_x_full),
    .pix_i     (el_left_i),
    .leave_i   (l_out1),
    .sum_o     (sum_l4),
    .variance_o(var_l4)
  );

  stereo_window_sums #(
    .Width (Width),
    .Window(Window)
  ) u_sums_right (
    .clk_i     (clk_i),
    .valid_i   (el_pixel),
    .x_i       (XAddrBits'(el_x_i)),
    .y_zero_i  (el_y_zero),
    .x_zero_i  (el_x_zero),
    .x_full_i  (el_x_full),
    .pix_i     (el_right_i),
    .leave_i   (r_out1),
    .sum_o     (sum_r4),
    .variance_o(var_r4)
  );

  // ---- Stage 1: right pixels of the last Disps columns, entering and leaving rows ----------------
  // view[k] = R(x - k) for the element at stage 1 (a pixel's first pass shifts its own in).
  logic [7:0] r_in_hist_q  [Disps];
  logic [7:0] r_out_hist_q [Disps];
  logic [7:0] r_in_view    [Disps];
  logic [7:0] r_out_view   [Disps];
  logic       shift1;
  assign shift1 = st_valid_q[1] && st_first_q[1];

  always_comb begin
    for (int k = 0; k < Disps; k++) begin
      if (st_first_q[1]) begin
        r_in_view[k]  = (k == 0) ? r_in1 : r_in_hist_q[k-1];
        r_out_view[k] = (k == 0) ? r_out1 : r_out_hist_q[k-1];
      end else begin
        r_in_view[k]  = r_in_hist_q[k];
        r_out_view[k] = r_out_hist_q[k];
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (shift1) begin
      for (int k = 0; k < Disps; k++) begin
        r_in_hist_q[k]  <= r_in_view[k];
        r_out_hist_q[k] <= r_out_view[k];
      end
    end
  end

  // ---- Stages 4 .. 6: right normalization and its history ----------------------------------------
  logic [STEREO_RSQRT_LUT_WIDTH-1:0] mant_r6;
  logic signed [EB-1:0]              exp_r6;
  logic [SumBits-1:0]                sum_r6;
  logic                              rsqrt_valid;

  stereo_rsqrt #(
    .LutFile (LutFile),
    .SideBits(SumBits)
  ) u_rsqrt_right (
    .clk_i     (clk_i),
    .rst_ni    (rst_ni),
    .flush_i   (flush_i),
    .valid_i   (st_valid_q[4]),
    .variance_i(var_r4),
    .side_i    (sum_r4),
    .valid_o   (rsqrt_valid),
    .mantissa_o(mant_r6),
    .exponent_o(exp_r6),
    .side_o    (sum_r6)
  );

  // M_R = mantissa << (9 - exponent) (hls::right_scale), shared by every unit.
  logic [VB-1:0] scale_r6;
  assign scale_r6 = VB'(mant_r6) << (5'd9 - 5'(exp_r6));

  logic [SumBits-1:0] rs_sum_q   [Disps];
  logic [VB-1:0]      rs_scale_q [Disps];
  logic [SumBits-1:0] rs_sum_view   [Disps];
  logic [VB-1:0]      rs_scale_view [Disps];
  logic               shift6;
  assign shift6 = st_valid_q[6] && st_first_q[6];

  always_comb begin
    for (int k = 0; k < Disps; k++) begin
      if (st_first_q[6]) begin
        rs_sum_view[k]   = (k == 0) ? sum_r6 : rs_sum_q[k-1];
        rs_scale_view[k] = (k == 0) ? scale_r6 : rs_scale_q[k-1];
      end else begin
        rs_sum_view[k]   = rs_sum_q[k];
        rs_scale_view[k] = rs_scale_q[k];
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (shift6) begin
      for (int k = 0; k < Disps; k++) begin
        rs_sum_q[k]   <= rs_sum_view[k];
        rs_scale_q[k] <= rs_scale_view[k];
      end
    end
  end

  // Left window: S_L to stage 6 (covariance), V_L on to the pixel stage.
  logic [SumBits-1:0] sum_l5_q;
  logic [SumBits-1:0] sum_l6_q;
  logic [VB-1:0]      var_l_q [5:8];

  always_ff @(posedge clk_i) begin
    sum_l5_q <= sum_l4;
    sum_l6_q <= sum_l5_q;
    var_l_q[5] <= var_l4;
    for (int s = 6; s <= 8; s++) var_l_q[s] <= var_l_q[s-1];
  end

  // ---- Stage 6: last searched disparity and range masks (registered into stage 7) --------------
  logic [DB-1:0]       disp_min6;
  logic [DB-1:0]       disp_max6;
  logic [XBits-1:0]    x6;
  logic [DB-1:0]       last_d6;
  logic [NumUnits-1:0] mask7_q;
  logic [DB-1:0]       last_d7_q;
  logic [DB-1:0]       last_d8_q;

  assign disp_min6 = bank_disp_min_q[st_tag_q[6]];
  assign disp_max6 = bank_disp_max_q[st_tag_q[6]];
  assign x6 = st_x_q[6];

  always_comb begin
    // last_d = min(DISP_MAX, x_centre - r) with x_centre = x - r; 0 left of the window.
    if (x6 < XBits'(2 * R)) last_d6 = '0;
    else if (x6 - XBits'(2 * R) < XBits'(disp_max6)) last_d6 = DB'(x6 - XBits'(2 * R));
    else last_d6 = disp_max6;
  end

  always_ff @(posedge clk_i) begin : masks
    logic [DB-1:0] d;
    for (int u = 0; u < NumUnits; u++) begin
      d = DB'({{(32 - PassBits){1'b0}}, st_pass_q[6]} * NumUnits + u);
      mask7_q[u] <= d >= disp_min6 && d <= last_d6;
    end
    last_d7_q <= last_d6;
    last_d8_q <= last_d7_q;
  end

  // ---- Matching units ---------------------------------------------------------------------------
  logic [UnitAddrBits-1:0] unit_addr0;
  logic [PassBits-1:0]     pass1;
  logic [PassBits-1:0]     pass6;
  logic [NumUnits*SB-1:0]  scores8;
  assign unit_addr0 = UnitAddrBits'({{(32 - PassBits){1'b0}}, el_pass_i} * Width
                                    + {{(32 - XBits){1'b0}}, el_x_i});
  assign pass1 = st_pass_q[1];
  assign pass6 = st_pass_q[6];

  for (genvar u = 0; u < NumUnits; u++) begin : g_unit
    logic [7:0]         r_in_tap;
    logic [7:0]         r_out_tap;
    logic [SumBits-1:0] sum_r_tap;
    logic [VB-1:0]      scale_r_tap;
    // The unit's disparity this pass: d = pass * NumUnits + u.
    always_comb begin
      r_in_tap    = r_in_view[u];
      r_out_tap   = r_out_view[u];
      sum_r_tap   = rs_sum_view[u];
      scale_r_tap = rs_scale_view[u];
      for (int p = 1; p < Passes; p++) begin
        if (pass1 == PassBits'(p)) begin
          r_in_tap  = r_in_view[p*NumUnits+u];
          r_out_tap = r_out_view[p*NumUnits+u];
        end
        if (pass6 == PassBits'(p)) begin
          sum_r_tap   = rs_sum_view[p*NumUnits+u];
          scale_r_tap = rs_scale_view[p*NumUnits+u];
        end
      end
    end

    stereo_match_unit #(
      .Width (Width),
      .Window(Window),
      .Passes(Passes)
    ) u_unit (
      .clk_i    (clk_i),
      .valid_i  (el_valid_i),
      .addr_i   (unit_addr0),
      .y_zero_i (el_y_zero),
      .x_zero_i (el_x_zero),
      .x_full_i (el_x_full),
      .l_in_i   (l_in1),
      .r_in_i   (r_in_tap),
      .l_out_i  (l_out1),
      .r_out_i  (r_out_tap),
      .sum_l_i  (sum_l6_q),
      .sum_r_i  (sum_r_tap),
      .scale_r_i(scale_r_tap),
      .mask_i   (mask7_q[u]),
      .score_o  (scores8[u*SB+:SB])
    );
  end

  // ---- Peak search (stage 8 ..) ---------------------------------------------------------------
  localparam integer PeakSideBits = 1 + 1 + 8 + DB + VB;  // tag, computed, left, last_d, V_L
  logic                    peak_valid;
  logic [SB-1:0]           best;
  logic [SB-1:0]           best_minus;
  logic [SB-1:0]           best_plus;
  logic [SB-1:0]           second;
  logic [DB-1:0]           best_d;
  logic [PeakSideBits-1:0] peak_side;
  logic                    pk_tag;
  logic                    pk_computed;
  logic [7:0]              pk_left;
  logic [DB-1:0]           pk_last_d;
  logic [VB-1:0]           pk_var_l;

  stereo_peak_search #(
    .NumUnits(NumUnits),
    .SideBits(PeakSideBits)
  ) u_peak (
    .clk_i       (clk_i),
    .rst_ni      (rst_ni),
    .flush_i     (flush_i),
    .valid_i     (st_valid_q[8]),
    .first_pass_i(st_first_q[8]),
    .last_pass_i (st_last_q[8]),
    .pass_i      (st_pass_q[8]),
    .scores_i    (scores8),
    .side_i      ({st_tag_q[8], st_computed_q[8], st_left_q[8], last_d8_q,
                   var_l_q[8]}),
    .valid_o     (peak_valid),
    .best_o      (best),
    .best_minus_o(best_minus),
    .best_plus_o (best_plus),
    .second_o    (second),
    .best_d_o    (best_d),
    .side_o      (peak_side)
  );
  assign {pk_tag, pk_computed, pk_left, pk_last_d, pk_var_l} = peak_side;

  // ---- Per-pixel stage ------------------------------------------------------------------------
  localparam integer UserBits = 2 + 1 + 8;  // mode, computed, left
  logic                pf_valid;
  logic [OutBits-1:0]  pf_disparity16;
  logic [7:0]          pf_reliability;
  logic [7:0]          pf_flags;
  logic [UserBits-1:0] pf_user;

  stereo_pixel_finish #(
    .LutFile (LutFile),
    .UserBits(UserBits)
  ) u_finish (
    .clk_i            (clk_i),
    .rst_ni           (rst_ni),
    .flush_i          (flush_i),
    .valid_i          (peak_valid),
    .user_i           ({bank_mode_q[pk_tag], pk_computed, pk_left}),
    .best_i           (best),
    .best_minus_i     (best_minus),
    .best_plus_i      (best_plus),
    .second_i         (second),
    .best_d_i         (best_d),
    .last_d_i         (pk_last_d),
    .variance_l_i     (pk_var_l),
    .texture_var_min_i(bank_texture_var_q[pk_tag]),
    .disp_min_i       (bank_disp_min_q[pk_tag]),
    .disp_max_i       (bank_disp_max_q[pk_tag]),
    .score_min_i      (bank_score_min_q[pk_tag]),
    .ambiguity_min_i  (bank_ambiguity_min_q[pk_tag]),
    .reliability_min_i(bank_reliability_min_q[pk_tag]),
    .valid_o          (pf_valid),
    .disparity16_o    (pf_disparity16),
    .reliability_o    (pf_reliability),
    .flags_o          (pf_flags),
    .user_o           (pf_user)
  );

  // ---- Result ---------------------------------------------------------------------------------
  logic [1:0] res_mode;
  logic       res_computed;
  logic [7:0] res_left;
  assign {res_mode, res_computed, res_left} = pf_user;

  logic                  result_valid_q;
  logic [ResultBits-1:0] result_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) result_valid_q <= 1'b0;
    else result_valid_q <= pf_valid && !flush_i
                           && (res_mode == 2'd1 || (res_mode == 2'd0 && res_computed));
  end

  always_ff @(posedge clk_i) begin
    result_q <= (res_mode == 2'd1) ? ResultBits'(res_left)
                                   : {pf_disparity16, pf_reliability, pf_flags};
  end

  // Stage valids that nothing but the next stage needs, the pass of stages without a mux.
  logic unused_stage;
  assign unused_stage = ^{rsqrt_valid, st_valid_q[2], st_valid_q[3], st_valid_q[5],
                          st_valid_q[7], st_last_q[7:1], st_computed_q[7:1]};

  assign result_valid_o = result_valid_q;
  assign result_o       = result_q;
endmodule
