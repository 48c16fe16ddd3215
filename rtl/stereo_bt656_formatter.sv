// SPDX-License-Identifier: Apache-2.0
// The engine's video output: frames as a BT.656-style stream of 8-bit samples, four per clock
// (docs/video-format.md is the specification; host/video's encode_frame emits the same bytes).
//
// video_data_o carries 4 consecutive samples when video_valid_o is high, sample 0 in [7:0];
// the stream is the sequence of valid words. Per frame: line 0 (EAV V=1, the 7-word header
// packet, SAV V=1, Width blanking words), then Height lines (EAV, SAV, Width pixel words).
//
// Results (result_i, in raster order of the positions the frame's mode consumes: mode 0 the
// computed rows Reach..Height-Reach-1 and columns Reach..Width-Reach-1, mode 1 every pixel,
// mode 2 none) go into a FIFO (stereo_result_fifo: FifoDepth x 26 bits, one block RAM); a result
// arriving with the FIFO full is dropped and overflow_o pulses. The sender emits one word per
// clock whenever it has one: border, blanking, timing and header words need no result, a
// computed position waits for its result.
//
// Frames: frame_start_i (with the frame's header values) fills a one-frame pending slot; the
// sender takes it as soon as the previous frame's last word is out (in the same clock, so
// back-to-back frames leave no gap). A frame_start_i with the slot already full replaces the
// pending frame (dropped: overflow_o pulses) and the sender later discards the dropped
// frame's results from the FIFO, so the frames after it stay aligned. Mode 3 (reserved) is
// sent as mode 2.
//
// flush_i empties the FIFO and drops the frame in progress and the pending one; a
// frame_start_i and a result in the same clock are kept (they belong to the new frame).
// busy_o: a frame is being sent or pending. Parameters: Width, Height up to 16383 (the header's
// 14-bit fields), odd Window (5..11) with 2 (3 + Window / 2) below either, FifoDepth a power
// of two. The count of results still to discard saturates at eight frames' worth or more
// (never reached: the engine cannot start frames that much faster than they are sent).
module stereo_bt656_formatter (
  clk_i,
  rst_ni,
  flush_i,
  frame_start_i,
  frame_number_i,
  status_i,
  mode_i,
  disp_min_i,
  disp_max_i,
  disp_offset_i,
  uniqueness_i,
  lr_max_diff_i,
  reliability_min_i,
  result_valid_i,
  result_i,
  video_valid_o,
  video_data_o,
  overflow_o,
  busy_o
);
`include "stereo_fixed_point.vh"
  parameter integer Width = 352;
  parameter integer Height = 288;
  parameter integer Window = 9;
  parameter integer FifoDepth = 4096;

  localparam integer ResultBits = 26;  // {disparity16[9:0], reliability[7:0], flags[7:0]}
  localparam integer Reach = 3 + Window / 2;  // census radius + window radius
  localparam integer FifoBits = $clog2(FifoDepth);
  localparam integer Line0Words = Width + 9;  // EAV, 7 header words, SAV, blanking
  localparam integer LineWords = Width + 2;  // EAV, SAV, pixels
  localparam integer LineBits = $clog2(Height + 1);
  localparam integer PosBits = $clog2(Line0Words);
  localparam integer ComputedResults = (Width - 2 * Reach) * (Height - 2 * Reach);
  localparam integer FrameResults = Width * Height;
  // Results still to discard for dropped frames; a few frames' worth, saturating.
  localparam integer SkipBits = $clog2(FrameResults + 1) + 3;
  localparam logic [SkipBits-1:0] SkipMax = '1;
  // The header packet: ADF, DID, SDID, DC = 21 user data words, checksum.
  localparam integer UserWords = 21;
  localparam logic [7:0] AncDid = 8'h53;
  localparam logic [7:0] AncSdid = 8'h01;
  localparam logic [6:0] FormatVersion = 7'd2;
  localparam logic [13:0] WidthField = 14'(Width);
  localparam logic [13:0] HeightField = 14'(Height);
  localparam logic [6:0] WindowField = 7'(Window);
  // Timing reference words FF 00 00 XY, XY = {1, F, V, H, V^H, F^H, F^V, F^V^H}, F = 0.
  localparam logic [31:0] EavBlanking = 32'hB600_00FF;
  localparam logic [31:0] SavBlanking = 32'hAB00_00FF;
  localparam logic [31:0] EavActive = 32'h9D00_00FF;
  localparam logic [31:0] SavActive = 32'h8000_00FF;
  localparam logic [31:0] BlankingWord = 32'h1080_1080;  // 0x80 0x10 0x80 0x10
  localparam logic [7:0] PayloadBase = 8'h10;
  localparam logic [7:0] LumaChroma = 8'h80;

  input  logic                  clk_i;
  input  logic                  rst_ni;
  input  logic                  flush_i;
  input  logic                  frame_start_i;
  input  logic [15:0]           frame_number_i;
  input  logic [6:0]            status_i;
  input  logic [1:0]            mode_i;
  input  logic [5:0]            disp_min_i;
  input  logic [5:0]            disp_max_i;
  input  logic [5:0]            disp_offset_i;
  input  logic [7:0]            uniqueness_i;
  input  logic [5:0]            lr_max_diff_i;
  input  logic [7:0]            reliability_min_i;
  input  logic                  result_valid_i;
  input  logic [ResultBits-1:0] result_i;
  output logic                  video_valid_o;
  output logic [31:0]           video_data_o;
  output logic                  overflow_o;
  output logic                  busy_o;

  // A frame's header values: {frame_number, status, mode, disp_min, disp_max, disp_offset,
  // uniqueness, lr_max_diff, reliability_min}.
  localparam integer HeaderBits = 16 + 7 + 2 + 6 + 6 + 6 + 8 + 6 + 8;

  // ---- Result FIFO: block RAM with its output register as the head --------------------------
  logic                  push;  // the result is taken (the FIFO is not full, or flushes)
  logic                  pop;  // the sender takes the head this clock
  logic                  head_valid;  // the FIFO's head holds the oldest result
  logic [ResultBits-1:0] head;
  logic [FifoBits+1:0]   fifo_count;

  stereo_result_fifo #(
    .FifoDepth(FifoDepth),
    .Bits     (ResultBits)
  ) u_fifo (
    .clk_i      (clk_i),
    .rst_ni     (rst_ni),
    .flush_i    (flush_i),
    .wr_valid_i (result_valid_i),
    .wr_data_i  (result_i),
    .wr_accept_o(push),
    .rd_valid_o (head_valid),
    .rd_data_o  (head),
    .rd_pop_i   (pop),
    .count_o    (fifo_count)
  );

  // ---- Pending and current frame --------------------------------------------------------------
  logic                  pend_valid_q;
  logic [HeaderBits-1:0] pend_header_q;
  logic [SkipBits-1:0]   pend_skip_q;  // results of dropped frames between current and pending
  logic                  active_q;
  logic [HeaderBits-1:0] cur_header_q;
  logic [SkipBits-1:0]   skip_q;  // results to discard before the current frame's
  logic [LineBits-1:0]   line_q;
  logic [PosBits-1:0]    pos_q;  // word within the line

  logic [15:0] cur_number;
  logic [6:0]  cur_status;
  logic [1:0]  cur_mode;
  logic [5:0]  cur_disp_min;
  logic [5:0]  cur_disp_max;
  logic [5:0]  cur_disp_offset;
  logic [7:0]  cur_uniqueness;
  logic [5:0]  cur_lr_max_diff;
  logic [7:0]  cur_reliability_min;
  assign {cur_number, cur_status, cur_mode, cur_disp_min, cur_disp_max, cur_disp_offset,
          cur_uniqueness, cur_lr_max_diff, cur_reliability_min} = cur_header_q;

  logic [HeaderBits-1:0] start_header;
  logic [1:0]            start_mode;
  logic [1:0]            pend_mode;
  assign start_mode   = (mode_i == 2'd3) ? 2'd2 : mode_i;
  assign start_header = {frame_number_i, status_i, start_mode, disp_min_i, disp_max_i,
                         disp_offset_i, uniqueness_i, lr_max_diff_i, reliability_min_i};
  assign pend_mode    = pend_header_q[HeaderBits-16-7-2 +: 2];

  // Results a frame of this mode consumes.
  function automatic logic [SkipBits-1:0] results_of(input logic [1:0] mode);
    case (mode)
      2'd0:    results_of = SkipBits'(ComputedResults);
      2'd1:    results_of = SkipBits'(FrameResults);
      default: results_of = '0;
    endcase
  endfunction

  // ---- The word at (line_q, pos_q) ------------------------------------------------------------
  logic        line0;
  logic        last_in_line;
  logic        last_word;
  logic [9:0]  pix_x;  // mod 1024: all the pattern needs
  logic [8:0]  pix_y;
  logic        computed;
  logic        want_result;  // this word is a pixel that consumes a result
  logic        skipping;
  logic        skip_pop;
  logic        use_pop;
  logic        emit;
  logic        take;  // the sender starts the pending frame at the next clock

  assign line0        = line_q == '0;
  assign last_in_line = line0 ? (pos_q == PosBits'(Line0Words - 1))
                              : (pos_q == PosBits'(LineWords - 1));
  assign last_word    = (line_q == LineBits'(Height)) && last_in_line;
  assign pix_x        = 10'(pos_q) - 10'd2;
  assign pix_y        = 9'(line_q) - 9'd1;
  // Image row line_q - 1 in Reach..Height-Reach-1, column pos_q - 2 in Reach..Width-Reach-1
  assign computed     = (line_q >= LineBits'(Reach + 1))
                     && (line_q < LineBits'(Height - Reach + 1))
                     && (pos_q >= PosBits'(Reach + 2))
                     && (pos_q < PosBits'(Width - Reach + 2));
  assign want_result  = active_q && !line0 && (pos_q >= PosBits'(2))
                     && ((cur_mode == 2'd0 && computed) || cur_mode == 2'd1);
  assign skipping     = skip_q != '0;
  assign skip_pop     = skipping && head_valid;
  assign use_pop      = want_result && !skipping && head_valid;
  assign pop          = skip_pop || use_pop;
  assign emit         = active_q && (!want_result || use_pop);
  assign take         = pend_valid_q && (!active_q || (emit && last_word));

  // Header packet: user data values, checksum, the 28 samples (sample 0 in [7:0]).
  logic [7*UserWords-1:0] udw;  // value i in [7i +: 7]
  logic [6:0]             checksum;
  logic [255:0]           anc;  // 7 words and a zero word (pos_q = 0 reads it)
  logic [31:0]            anc_word;

  assign udw = {{6'd0, cur_reliability_min[7]}, cur_reliability_min[6:0],
                7'd0, {1'b0, cur_lr_max_diff},
                {6'd0, cur_uniqueness[7]}, cur_uniqueness[6:0],
                7'd0, {1'b0, cur_disp_offset},
                {1'b0, cur_disp_max}, {1'b0, cur_disp_min},
                WindowField,
                HeightField[13:7], HeightField[6:0],
                WidthField[13:7], WidthField[6:0],
                {5'd0, cur_mode},
                cur_status,
                {5'd0, cur_number[15:14]}, cur_number[13:7], cur_number[6:0],
                FormatVersion};

  always_comb begin
    checksum = '0;
    for (int i = 0; i < UserWords; i++) checksum = checksum + udw[7 * i +: 7];
    anc[47:0] = {8'(UserWords), AncSdid, AncDid, 8'hFF, 8'hFF, 8'h00};
    for (int i = 0; i < UserWords; i++) begin
      anc[48 + 8 * i +: 8] = PayloadBase + {1'b0, udw[7 * i +: 7]};
    end
    anc[216 +: 8] = PayloadBase + {1'b0, checksum};
    anc[255:224] = '0;
  end

  logic [2:0] anc_index;  // header word pos_q - 1
  assign anc_index = pos_q[2:0] - 3'd1;
  assign anc_word  = anc[{anc_index, 5'd0} +: 32];

  // Pixel words: disparity, reliability and flags of a result, a border pixel or the pattern.
  logic [9:0]  pix_disp;
  logic [7:0]  pix_rel;
  logic [6:0]  pix_flags;  // bit 7 (unused by the engine) is not sent
  logic [7:0]  luma;
  logic [31:0] pixel_word;
  logic [31:0] word;

  always_comb begin
    if (cur_mode[1]) begin  // test pattern
      pix_disp  = pix_x + {pix_y, 1'b0} + cur_number[9:0];
      pix_rel   = pix_x[7:0] ^ pix_y[7:0];
      pix_flags = pix_y[6:0] + cur_number[6:0];
    end else if (computed) begin
      pix_disp  = head[25:16];
      pix_rel   = head[15:8];
      pix_flags = head[6:0];
    end else begin
      pix_disp  = '0;
      pix_rel   = '0;
      pix_flags = STEREO_FLAG_BORDER[6:0];
    end
    if (head[7:0] == 8'd0) luma = 8'd1;
    else if (head[7:0] == 8'd255) luma = 8'd254;
    else luma = head[7:0];
    if (cur_mode == 2'd1) begin
      pixel_word = {luma, LumaChroma, luma, LumaChroma};
    end else begin
      pixel_word = {PayloadBase + {1'b0, pix_rel[3:0], 3'b000},
                    PayloadBase + {1'b0, pix_disp[2:0], pix_rel[7:4]},
                    PayloadBase + {1'b0, pix_disp[9:3]},
                    PayloadBase + {1'b0, pix_flags}};
    end
    if (line0) begin
      if (pos_q == '0) word = EavBlanking;
      else if (pos_q < PosBits'(8)) word = anc_word;
      else if (pos_q == PosBits'(8)) word = SavBlanking;
      else word = BlankingWord;
    end else begin
      if (pos_q == '0) word = EavActive;
      else if (pos_q == PosBits'(1)) word = SavActive;
      else word = pixel_word;
    end
  end

  // ---- Sequencing -------------------------------------------------------------------------------
  logic [SkipBits-1:0] skip_left;
  logic [SkipBits:0]   skip_sum;
  logic [SkipBits:0]   pend_skip_sum;
  logic                pend_drop;

  assign skip_left     = skip_q - {{(SkipBits - 1){1'b0}}, skip_pop};
  assign skip_sum      = {1'b0, skip_left} + {1'b0, pend_skip_q};
  assign pend_skip_sum = {1'b0, pend_skip_q} + {1'b0, results_of(pend_mode)};
  assign pend_drop     = frame_start_i && pend_valid_q && !take;

  logic video_valid_q;
  logic [31:0] video_data_q;
  logic overflow_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      pend_valid_q  <= 1'b0;
      pend_header_q <= '0;
      pend_skip_q   <= '0;
      active_q      <= 1'b0;
      cur_header_q  <= '0;
      skip_q        <= '0;
      line_q        <= '0;
      pos_q         <= '0;
      video_valid_q <= 1'b0;
      video_data_q  <= '0;
      overflow_q    <= 1'b0;
    end else if (flush_i) begin
      pend_valid_q  <= frame_start_i;
      pend_header_q <= start_header;
      pend_skip_q   <= '0;
      active_q      <= 1'b0;
      skip_q        <= '0;
      line_q        <= '0;
      pos_q         <= '0;
      video_valid_q <= 1'b0;
      overflow_q    <= 1'b0;
    end else begin
      // Pending slot.
      if (frame_start_i) begin
        pend_valid_q  <= 1'b1;
        pend_header_q <= start_header;
        if (pend_drop) begin
          pend_skip_q <= pend_skip_sum[SkipBits] ? SkipMax : pend_skip_sum[SkipBits-1:0];
        end else begin
          pend_skip_q <= '0;
        end
      end else if (take) begin
        pend_valid_q <= 1'b0;
      end
      // Sender.
      if (take) begin
        active_q     <= 1'b1;
        cur_header_q <= pend_header_q;
        skip_q       <= skip_sum[SkipBits] ? SkipMax : skip_sum[SkipBits-1:0];
        line_q       <= '0;
        pos_q        <= '0;
      end else begin
        skip_q <= skip_left;
        if (emit) begin
          if (last_word) begin
            active_q <= 1'b0;
          end else if (last_in_line) begin
            line_q <= line_q + LineBits'(1);
            pos_q  <= '0;
          end else begin
            pos_q <= pos_q + PosBits'(1);
          end
        end
      end
      video_valid_q <= emit;
      if (emit) video_data_q <= word;
      overflow_q <= (result_valid_i && !push) || pend_drop;
    end
  end

  assign video_valid_o = video_valid_q;
  assign video_data_o  = video_data_q;
  assign overflow_o    = overflow_q;
  assign busy_o        = active_q || pend_valid_q;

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
  // The FIFO never holds more than its RAM and head, and the sender takes only a held head.
  a_fifo_count: assert property (@(posedge clk_i) disable iff (!checks_on_q)
                                fifo_count <= (FifoBits + 2)'(FifoDepth + 1));
  a_pop_held: assert property (@(posedge clk_i) disable iff (!checks_on_q) !pop || head_valid);
`endif
endmodule
