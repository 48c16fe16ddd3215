// SPDX-License-Identifier: Apache-2.0
// The stereo engine with AXI4-Stream video ports, for a Vivado block design or a LiteX SoC:
// stereo_engine unchanged inside, an AXI4-Stream slave for the camera pair in front of its
// camera port, and an AXI4-Stream master with one transfer per output pixel, decoded from the
// engine's BT.656-style stream (docs/video-format.md), behind a FIFO. The video convention is
// AMD's (PG044, UG934) and Intel's: tuser[0] start of frame on a frame's first pixel, tlast on
// each line's last pixel. The MCU bus and the BT.656 stream stay as they are.
//
//   s_axis_video_* -> camera port -> stereo_engine -> video_* (BT.656 stream, also an output)
//                                          mcu_* <->     |
//                                                        v
//                          decoder (timing codes, header mode, pixel words) -> FIFO
//                                                        -> m_axis_video_*
//
// Slave (camera): tdata = {right[7:0], left[7:0]}; tuser[0] marks a frame's first pixel (the
// engine's cam_frame_start_i), the first pixel after a tlast is a line start
// (cam_line_start_i; after reset too), tready is the engine's cam_ready_o. A line whose tlast
// comes early or late breaks the frame's geometry: the engine abandons the frame
// (STATUS.SYNC_LOST) and waits for the next tuser[0].
//
// Master (results), tdata per pixel, every pixel of the frame in raster order (the border
// positions as the engine sends them: BORDER flags, disparity and reliability 0):
//   modes 0, 2: [9:0] disparity16 (1/16 px, relative to DISP_OFFSET), [15:10] 0,
//               [23:16] reliability, [31:24] flags (bit 7 always 0)
//   mode 1:     [7:0] the left luma as the stream carries it (1..254), [31:8] 0
// tuser[0] on a frame's first pixel, tlast on the last pixel of each line. While tvalid is
// high and tready low, tdata, tuser, tlast and tvalid hold (checked by assertions).
//
// Back-pressure: the engine cannot be stalled, so its pixels go into a FIFO of AxisFifoDepth
// entries (plus the output register). Overflow rule: a pixel that finds the FIFO full is
// dropped together with every later pixel of its frame, even once the FIFO has room again;
// the master's frame ends there (mid-line: without tlast). The next frame is taken from its
// first pixel on, with tuser[0] (if the FIFO is still full then, it is cut too). overflow_o
// pulses for one clock per frame so cut, overflow_count_o counts them (16 bits, saturating;
// cleared only by reset). Frames the engine abandons (SYNC_LOST, CTRL.SOFT_RESET) also end
// early on the master: a sink resynchronizes on tuser[0], as AMD's VDMA does after an early
// start of frame.
//
// Clock and reset: one clock for everything (clk_i; the MCU bus is asynchronous to it, as in
// stereo_engine); rst_ni is active low, asserted asynchronously and released through
// stereo_reset_sync, here as in the engine. Parameters: stereo_engine's, and AxisFifoDepth (a
// power of two; 1024 x 34 bits is one RAMB36 on a 7-series part).
module stereo_engine_axis (
  clk_i,
  rst_ni,
  s_axis_video_tdata_i,
  s_axis_video_tvalid_i,
  s_axis_video_tready_o,
  s_axis_video_tuser_i,
  s_axis_video_tlast_i,
  m_axis_video_tdata_o,
  m_axis_video_tvalid_o,
  m_axis_video_tready_i,
  m_axis_video_tuser_o,
  m_axis_video_tlast_o,
  mcu_cs_ni,
  mcu_rd_ni,
  mcu_wr_ni,
  mcu_addr_i,
  mcu_data_i,
  mcu_data_o,
  mcu_data_oe_o,
  video_valid_o,
  video_data_o,
  overflow_o,
  overflow_count_o
);
`include "stereo_fixed_point.vh"
  parameter integer Width = 352;
  parameter integer Height = 288;
  parameter integer Window = 9;
  parameter integer NumUnits = 64;
  parameter integer FifoDepth = 4096;  // the BT.656 formatter's result FIFO
  parameter integer BandRows = STEREO_RECT_DEFAULT_BAND_ROWS;
  parameter integer AxisFifoDepth = 1024;  // the master's pixel FIFO
  localparam integer AxisFifoBits = $clog2(AxisFifoDepth);
  localparam integer XBits = $clog2(Width);
  localparam integer EntryBits = 34;  // {tuser[0], tlast, tdata[31:0]}
  localparam logic [7:0] PayloadBase = 8'h10;
  // The XY byte of the timing references (docs/video-format.md).
  localparam logic [7:0] XyEavBlanking = 8'hB6;
  localparam logic [7:0] XyEavActive = 8'h9D;
  localparam logic [7:0] XySavActive = 8'h80;
  localparam logic [2:0] HeaderModeWord = 3'd2;  // UDW 5, the mode: sample 11, [31:24] of word 2

  input  logic        clk_i;
  input  logic        rst_ni;
  input  logic [15:0] s_axis_video_tdata_i;
  input  logic        s_axis_video_tvalid_i;
  output logic        s_axis_video_tready_o;
  input  logic [0:0]  s_axis_video_tuser_i;
  input  logic        s_axis_video_tlast_i;
  output logic [31:0] m_axis_video_tdata_o;
  output logic        m_axis_video_tvalid_o;
  input  logic        m_axis_video_tready_i;
  output logic [0:0]  m_axis_video_tuser_o;
  output logic        m_axis_video_tlast_o;
  input  logic        mcu_cs_ni;
  input  logic        mcu_rd_ni;
  input  logic        mcu_wr_ni;
  input  logic [7:0]  mcu_addr_i;
  input  logic [7:0]  mcu_data_i;
  output logic [7:0]  mcu_data_o;
  output logic        mcu_data_oe_o;
  output logic        video_valid_o;
  output logic [31:0] video_data_o;
  output logic        overflow_o;
  output logic [15:0] overflow_count_o;

  // The wrapper's control state is reset like the engine's (its own synchronizer on the same
  // rst_ni releases at the same edge).
  logic rst_n;
  stereo_reset_sync u_reset_sync (
    .clk_i (clk_i),
    .rst_ni(rst_ni),
    .rst_no(rst_n)
  );

  // ---- Slave: the camera pair -----------------------------------------------------------------
  logic cam_ready;
  logic line_next_q;  // the next transfer starts a line: the last one had tlast (or reset)

  always_ff @(posedge clk_i or negedge rst_n) begin
    if (!rst_n) begin
      line_next_q <= 1'b1;
    end else if (s_axis_video_tvalid_i && cam_ready) begin
      line_next_q <= s_axis_video_tlast_i;
    end
  end
  assign s_axis_video_tready_o = cam_ready;

  stereo_engine #(
    .Width    (Width),
    .Height   (Height),
    .Window   (Window),
    .NumUnits (NumUnits),
    .FifoDepth(FifoDepth),
    .BandRows (BandRows)
  ) u_engine (
    .clk_i            (clk_i),
    .rst_ni           (rst_ni),
    .cam_valid_i      (s_axis_video_tvalid_i),
    .cam_frame_start_i(s_axis_video_tuser_i[0]),
    .cam_line_start_i (line_next_q),
    .cam_left_i       (s_axis_video_tdata_i[7:0]),
    .cam_right_i      (s_axis_video_tdata_i[15:8]),
    .cam_ready_o      (cam_ready),
    .mcu_cs_ni        (mcu_cs_ni),
    .mcu_rd_ni        (mcu_rd_ni),
    .mcu_wr_ni        (mcu_wr_ni),
    .mcu_addr_i       (mcu_addr_i),
    .mcu_data_i       (mcu_data_i),
    .mcu_data_o       (mcu_data_o),
    .mcu_data_oe_o    (mcu_data_oe_o),
    .video_valid_o    (video_valid_o),
    .video_data_o     (video_data_o)
  );

  // ---- Decoder: the BT.656 stream back into pixels ----------------------------------------------
  // 0xFF 0x00 0x00 occurs in a well-formed stream only as a timing reference; a frame begins
  // with its line-0 EAV, an image line's pixels follow its SAV (V = 0), Width of them.
  logic       timing;
  logic [7:0] xy;
  logic       dec_frame_q;  // a frame has begun (its line-0 EAV)
  logic       dec_line0_q;  // in line 0: the header words
  logic [2:0] dec_hdr_q;  // header words seen in line 0 (saturates at 7)
  logic [1:0] dec_mode_q;  // the frame's output mode, from its header
  logic       dec_pixels_q;  // the next words are an image line's pixels
  logic [XBits-1:0] dec_x_q;
  logic       dec_sof_q;  // the next pixel is the frame's first
  logic       pix_valid;
  logic       pix_last;
  logic [31:0] pix_data;

  assign timing    = video_valid_o && video_data_o[23:0] == 24'h0000FF;
  assign xy        = video_data_o[31:24];
  assign pix_valid = video_valid_o && !timing && dec_frame_q && dec_pixels_q;
  assign pix_last  = dec_x_q == XBits'(Width - 1);

  // A pixel word's samples Cb, Y0, Cr, Y1 (sample 0 in [7:0]) each 0x10 + a 7-bit value.
  logic [6:0] v_cb;
  logic [6:0] v_y0;
  logic [6:0] v_cr;
  logic [6:0] v_y1;
  logic [7:0] sample_y0;
  assign sample_y0 = video_data_o[15:8];
  assign v_cb = 7'(video_data_o[7:0] - PayloadBase);
  assign v_y0 = 7'(sample_y0 - PayloadBase);
  assign v_cr = 7'(video_data_o[23:16] - PayloadBase);
  assign v_y1 = 7'(video_data_o[31:24] - PayloadBase);
  always_comb begin
    if (dec_mode_q == 2'd1) begin
      pix_data = {24'd0, sample_y0};  // luma, sent as itself
    end else begin
      pix_data = {1'b0, v_cb, v_cr[3:0], v_y1[6:3], 6'd0, v_y0, v_cr[6:4]};
    end
  end

  always_ff @(posedge clk_i or negedge rst_n) begin
    if (!rst_n) begin
      dec_frame_q  <= 1'b0;
      dec_line0_q  <= 1'b0;
      dec_hdr_q    <= '0;
      dec_mode_q   <= '0;
      dec_pixels_q <= 1'b0;
      dec_x_q      <= '0;
      dec_sof_q    <= 1'b0;
    end else if (timing) begin
      dec_pixels_q <= 1'b0;
      if (xy == XyEavBlanking) begin
        dec_frame_q <= 1'b1;
        dec_line0_q <= 1'b1;
        dec_hdr_q   <= '0;
        dec_sof_q   <= 1'b1;
      end else if (xy == XyEavActive) begin
        dec_line0_q <= 1'b0;
      end else if (xy == XySavActive) begin
        dec_pixels_q <= 1'b1;
        dec_x_q      <= '0;
      end
    end else if (video_valid_o) begin
      if (dec_line0_q && dec_hdr_q != 3'd7) begin
        dec_hdr_q <= dec_hdr_q + 3'd1;
        if (dec_hdr_q == HeaderModeWord) dec_mode_q <= v_y1[1:0];
      end
      if (pix_valid) begin
        dec_sof_q <= 1'b0;
        dec_x_q   <= dec_x_q + XBits'(1);
        if (pix_last) dec_pixels_q <= 1'b0;
      end
    end
  end

  // ---- FIFO and master --------------------------------------------------------------------------
  logic [EntryBits-1:0]  fifo_mem [AxisFifoDepth];
  logic [AxisFifoBits:0] wr_ptr_q;
  logic [AxisFifoBits:0] rd_ptr_q;
  logic [AxisFifoBits:0] ram_count;
  logic                  ram_full;
  logic                  ram_empty;
  logic                  push;
  logic                  rd_en;
  logic                  pop;
  logic                  head_valid_q;
  logic [EntryBits-1:0]  head_q;
  logic                  drop_q;  // the frame lost a pixel: its later pixels are dropped too
  logic                  drop_start;
  logic                  overflow_q;
  logic [15:0]           overflow_count_q;
  logic                  frame_begin;  // the stream's next frame begins: drop no more

  assign ram_count   = wr_ptr_q - rd_ptr_q;
  assign ram_full    = ram_count[AxisFifoBits];
  assign ram_empty   = ram_count == '0;
  assign frame_begin = timing && xy == XyEavBlanking;
  assign push        = pix_valid && !drop_q && !ram_full;
  assign drop_start  = pix_valid && !drop_q && ram_full;
  assign pop         = head_valid_q && m_axis_video_tready_i;
  assign rd_en       = !ram_empty && (!head_valid_q || pop);

  always_ff @(posedge clk_i) begin
    if (push) fifo_mem[wr_ptr_q[AxisFifoBits-1:0]] <= {dec_sof_q, pix_last, pix_data};
  end

  always_ff @(posedge clk_i) begin
    if (rd_en) head_q <= fifo_mem[rd_ptr_q[AxisFifoBits-1:0]];
  end

  always_ff @(posedge clk_i or negedge rst_n) begin
    if (!rst_n) begin
      wr_ptr_q         <= '0;
      rd_ptr_q         <= '0;
      head_valid_q     <= 1'b0;
      drop_q           <= 1'b0;
      overflow_q       <= 1'b0;
      overflow_count_q <= '0;
    end else begin
      wr_ptr_q <= wr_ptr_q + {{AxisFifoBits{1'b0}}, push};
      rd_ptr_q <= rd_ptr_q + {{AxisFifoBits{1'b0}}, rd_en};
      if (rd_en) head_valid_q <= 1'b1;
      else if (pop) head_valid_q <= 1'b0;
      if (frame_begin) drop_q <= 1'b0;
      else if (drop_start) drop_q <= 1'b1;
      overflow_q <= drop_start;
      if (drop_start && overflow_count_q != 16'hFFFF) overflow_count_q <= overflow_count_q + 16'd1;
    end
  end

  assign m_axis_video_tvalid_o   = head_valid_q;
  assign m_axis_video_tuser_o[0] = head_q[33];
  assign m_axis_video_tlast_o    = head_q[32];
  assign m_axis_video_tdata_o    = head_q[31:0];
  assign overflow_o              = overflow_q;
  assign overflow_count_o        = overflow_count_q;

  // Y1's low 3 bits of v are always 0 in a pixel word (the header's mode needs only [1:0]).
  logic unused_axis;
  assign unused_axis = v_y1[2];

`ifndef SYNTHESIS
  // AXI4-Stream: once tvalid is high it stays high, with the same tdata, tuser and tlast, until
  // the transfer (tready high). The FIFO never takes an entry beyond its depth.
  logic                 stalled_q;
  logic [EntryBits-1:0] stalled_entry_q;
  always_ff @(posedge clk_i or negedge rst_n) begin
    if (!rst_n) begin
      stalled_q <= 1'b0;
    end else begin
      if (stalled_q) begin
        assert (m_axis_video_tvalid_o)
        else $error("stereo_engine_axis: tvalid fell while stalled");
        assert ({m_axis_video_tuser_o[0], m_axis_video_tlast_o, m_axis_video_tdata_o}
                == stalled_entry_q)
        else $error("stereo_engine_axis: tdata/tuser/tlast changed while stalled");
      end
      assert (ram_count <= (AxisFifoBits + 1)'(AxisFifoDepth))
      else $error("stereo_engine_axis: FIFO count %0d above its depth", ram_count);
      assert (!(push && ram_full)) else $error("stereo_engine_axis: push into a full FIFO");
      stalled_q <= m_axis_video_tvalid_o && !m_axis_video_tready_i;
    end
  end
  always_ff @(posedge clk_i) begin
    stalled_entry_q <= {m_axis_video_tuser_o[0], m_axis_video_tlast_o, m_axis_video_tdata_o};
  end
`endif
endmodule
