// SPDX-License-Identifier: Apache-2.0
// The rectifier (hls_cpp/README.md "Stage 0"), bit for bit hls::rectify for both cameras: per
// output pixel a source coordinate interpolated from the 4 grid nodes of its cell
// (rect_source), then a bilinear sample of the raw image (rect_sample) with the columns clamped
// to the image and the rows to the band of output row y (max(0, y - Reach) .. min(Height - 1,
// y + Reach), Reach = BandRows / 2 - 1). It sits between the camera pins and stereo_input_sync;
// both of its streams follow the camera protocol (stereo_input_sync's header): a pixel moves on
// a rising edge with valid && ready, frame_start marks the first pixel of a frame, line_start
// the first of every other line.
//
// Frames. enable_i is sampled with each frame's first pixel.
// - Pass-through frames (enable_i = 0): out_* = cam_* and cam_ready_o = out_ready_i,
//   combinationally, from that frame start to the next frame start with enable_i = 1 (which
//   the rectifier takes itself); the idle pixels between such frames pass too, so the engine
//   behaves exactly as without the rectifier. Reset starts in this mode.
// - Rectified frames (enable_i = 1): camera pixel (x, r) is written into line buffer
//   r mod BandRows of its camera's band. Input row r is taken only while
//   r <= rd_y + Reach + 1 (rd_y: output rows all of whose pixels have read the band), else
//   cam_ready_o = 0; output pixel (x, y) reads the band once input rows 0 .. min(y + Reach,
//   Height - 1) are complete. So output row y is read while input row y + Reach + 1 is written:
//   a camera that sends a pixel per clock is held only when it is ahead of the output, and a
//   sensor that cannot wait needs Reach + 1 lines of vertical blanking (after its last line the
//   output still has Reach + 1 rows to produce; the band's throughput rule).
// - A frame's first pixel (either kind) is taken only once the previous rectified frame's last
//   output pixel has left: until then cam_ready_o = 0, whatever is presented. Between frames,
//   valid pixels without a frame start are taken and dropped (unless in pass-through mode).
// - Geometry (rectified frames): a frame start while the frame is incomplete, a line start
//   before Width pixels or after the last line, a pixel beyond Width drop the frame: nothing
//   more of it leaves (an output frame already started simply stops), sync_lost_o pulses (one
//   clock, registered) and nothing is accepted until the next frame start. The offending pixel
//   is taken and dropped, except a frame start: in the clock it breaks the frame cam_ready_o is
//   0, and at the next clock the rectifier is idle and takes it. abandon_i drops a rectified
//   frame likewise (cam_ready_o = 0 while it is high, no sync_lost_o); in pass-through mode it
//   does nothing (stereo_input_sync gets the same soft reset).
//
// Output and stalls: one pixel per clock while out_ready_i, any out_ready_i pattern. Stages 4
// to 6 advance when the output register is empty or taken; stages 0 to 3 advance with them
// unless the pixel in stage 3 waits for its input rows (then a bubble enters stage 4). The
// source coordinates need only the map, so they run up to 3 pixels ahead of the band reads.
// Latency: a band read (stage 3) reaches the output register 3 edges later; a frame's first
// pixel is on out_* 3 edges after the edge that writes the last pixel of input row
// min(Reach, Height - 1), and at least 6 edges after the frame start.
//
// Map RAM (map_*): byte map_addr_i = (gy * 32 + gx) * 8 + k holds byte k of node (gx, gy):
// left sx (k = 0, 1), left sy, right sx, right sy, int16 little endian (rect_map_address).
// Writes go to the back buffer (the one not active); nodes outside the grid are not stored.
// Four banks by (gx, gy) parity, 64-bit words with byte writes, both buffers in each bank
// ({buffer, gy >> 1, gx >> 1}): the 4 nodes of a cell are read in one clock. map_swap_i sets
// map_swap_pending_o; the next frame start that is taken (rectified or pass-through) swaps
// active and back and clears it (a request in that same clock counts for the frame start
// after). Frame starts are taken only when no rectified frame is in flight, so every pixel of
// a frame reads the buffer that was active at its first pixel, and writes while frames run
// (to the back buffer) never change a frame. Reads (active buffer) and writes (back buffer)
// never meet at one address, so read-first or write-first does not matter. A write in the
// clock of a swap goes to the buffer that becomes active there, before the frame's first map
// read. Reset: buffer 0 active, no swap pending; the contents are undefined until written
// (no reset): write a whole grid into the back buffer before a frame rectifies through it.
//
// Band RAM: per camera four banks by (column, row) parity, address {x >> 1, (r mod BandRows)
// >> 1}: the 2x2 pixels of a sample are read in one clock (when a column or row clamps, both of
// its pixels come from one bank). The write rule keeps writes out of the rows that any pixel not
// yet sampled can read, so a read never meets a write at one address: read-first or
// write-first gives the same results. Data RAMs and pipeline data registers have no reset.
//
// Pipeline:
//   0 issue (x, y): map banks read         3 source coordinate: clamps, band banks read
//   1 rect_source's top/bottom rows         4 rect_sample's top/bottom rows
//   2 rect_source's vertical interpolation  5 rect_sample's vertical interpolation
//   6 output register
module stereo_rectifier (
  clk_i,
  rst_ni,
  enable_i,
  abandon_i,
  cam_valid_i,
  cam_frame_start_i,
  cam_line_start_i,
  cam_left_i,
  cam_right_i,
  cam_ready_o,
  out_valid_o,
  out_frame_start_o,
  out_line_start_o,
  out_left_o,
  out_right_o,
  out_ready_i,
  map_wr_i,
  map_addr_i,
  map_wdata_i,
  map_swap_i,
  map_swap_pending_o,
  map_active_o,
  sync_lost_o
);
`include "stereo_fixed_point.vh"
  parameter integer Width = 352;
  parameter integer Height = 288;
  parameter integer BandRows = STEREO_RECT_DEFAULT_BAND_ROWS;  // a power of two >= 4

  localparam integer GS = STEREO_RECT_GRID_SHIFT;
  localparam integer FB = STEREO_RECT_COORD_FRAC_BITS;
  localparam integer NodeBits = 8 * STEREO_RECT_MAP_NODE_BYTES;  // 4 int16 coordinates
  localparam integer CB = NodeBits / 4;                          // one coordinate
  localparam integer LaneBits = $clog2(STEREO_RECT_MAP_NODE_BYTES);
  localparam integer RowNodeBits = $clog2(STEREO_RECT_MAP_ROW_NODES);
  localparam integer MapAddrBits = 13;
  localparam integer GyFieldBits = MapAddrBits - LaneBits - RowNodeBits;
  localparam integer GridCols = (Width + (1 << GS) - 1) / (1 << GS) + 1;
  localparam integer GridRows = (Height + (1 << GS) - 1) / (1 << GS) + 1;
  localparam integer GxhBits = ((GridCols + 1) / 2 > 1) ? $clog2((GridCols + 1) / 2) : 1;
  localparam integer GyhBits = ((GridRows + 1) / 2 > 1) ? $clog2((GridRows + 1) / 2) : 1;
  localparam integer MapBankAddrBits = 1 + GyhBits + GxhBits;  // {buffer, gy >> 1, gx >> 1}
  localparam integer MapBankDepth = 1 << MapBankAddrBits;
  localparam integer Reach = BandRows / 2 - 1;
  localparam integer SlotBits = $clog2(BandRows);
  localparam integer HalfWidth = (Width + 1) / 2;
  localparam integer ColhBits = (HalfWidth > 1) ? $clog2(HalfWidth) : 1;
  localparam integer BandAddrBits = ColhBits + SlotBits - 1;  // {x >> 1, slot >> 1}
  localparam integer BandDepth = HalfWidth * (BandRows / 2);
  localparam integer XB = $clog2(Width + 1);  // pixels of a line: 0 .. Width
  localparam integer XW = $clog2(Width);      // a column
  localparam integer YW = $clog2(Height);     // a row
  localparam integer RW = $clog2(Height + BandRows + 1);  // row arithmetic
  localparam integer IW = CB - FB + 1;  // whole part of a coordinate, + 1 (xi + 1), signed
  localparam integer IM = IW - 1;       // its magnitude
  localparam integer TW = CB + GS + 2;      // rect_source's rows (16 * coordinate), signed
  localparam integer SW = CB + 2 * GS + 2;  // rect_source's sum (256 * coordinate), signed
  localparam integer PW = 8 + FB + 1;       // rect_sample's rows (64 * pixel)
  localparam integer QW = 8 + 2 * FB + 2;   // rect_sample's sum (4096 * pixel)

  input  logic                   clk_i;
  input  logic                   rst_ni;
  input  logic                   enable_i;
  input  logic                   abandon_i;
  input  logic                   cam_valid_i;
  input  logic                   cam_frame_start_i;
  input  logic                   cam_line_start_i;
  input  logic [7:0]             cam_left_i;
  input  logic [7:0]             cam_right_i;
  output logic                   cam_ready_o;
  output logic                   out_valid_o;
  output logic                   out_frame_start_o;
  output logic                   out_line_start_o;
  output logic [7:0]             out_left_o;
  output logic [7:0]             out_right_o;
  input  logic                   out_ready_i;
  input  logic                   map_wr_i;
  input  logic [MapAddrBits-1:0] map_addr_i;
  input  logic [7:0]             map_wdata_i;
  input  logic                   map_swap_i;
  output logic                   map_swap_pending_o;
  output logic                   map_active_o;
  output logic                   sync_lost_o;

  // ---- Frame control ------------------------------------------------------------------------
  logic          pass_q;        // pass-through mode (reset; a pass-through frame start taken)
  logic          in_rect_q;     // a rectified frame is coming in (incomplete)
  logic          out_active_q;  // a rectified frame's output is not done
  logic [XB-1:0] wx_q;          // pixels of the current input line taken
  logic [YW-1:0] wy_q;          // current input line
  logic [RW-1:0] rows_done_q;   // complete input rows of the frame
  logic [RW-1:0] rd_y_q;        // output rows whose pixels have all read the band
  logic          active_q;      // active map buffer
  logic          pending_q;     // swap requested
  logic          sync_lost_q;
  logic          adv_o;         // the output side (stages 4 to 6) advances

  logic          pt;            // this clock passes the camera through
  logic          rect_ready;
  logic          start;         // a rectified frame's first pixel is taken
  logic          accept;        // a later pixel of the rectified frame is taken
  logic          broken;        // the camera broke the frame's geometry
  logic          kill;          // the rectified frame (input and output) is dropped
  logic          frame_taken;   // a frame start is taken (either kind): the swap point
  logic [XW-1:0] wr_x;
  logic [YW-1:0] wr_y;
  logic [RW-1:0] expect_row;    // the row the next pixel belongs to
  logic          gate;          // that row may be written

  assign expect_row = (wx_q == XB'(Width)) ? RW'(wy_q) + RW'(1) : RW'(wy_q);
  assign gate = expect_row <= rd_y_q + RW'(Reach + 1);

  always_comb begin
    pt         = 1'b0;
    rect_ready = 1'b0;
    start      = 1'b0;
    accept     = 1'b0;
    broken     = 1'b0;
    kill       = 1'b0;
    wr_x       = '0;
    wr_y       = '0;
    if (pass_q) begin
      if (cam_valid_i && cam_frame_start_i && enable_i) begin
        rect_ready = 1'b1;
        start      = 1'b1;
      end else begin
        pt = 1'b1;
      end
    end else if (abandon_i) begin
      kill = 1'b1;  // (nothing to drop when idle)
    end else if (in_rect_q) begin
      if (cam_frame_start_i) begin
        broken = cam_valid_i;  // waits, and is taken next clock
      end else if (cam_line_start_i) begin
        if (wx_q != XB'(Width) || wy_q == YW'(Height - 1)) begin
          broken     = cam_valid_i;
          rect_ready = 1'b1;  // the offending pixel is taken and dropped
        end else begin
          rect_ready = gate;
          accept     = cam_valid_i && gate;
          wr_x       = '0;
          wr_y       = wy_q + YW'(1);
        end
      end else if (wx_q == XB'(Width)) begin
        broken     = cam_valid_i;
        rect_ready = 1'b1;
      end else begin
        rect_ready = gate;
        accept     = cam_valid_i && gate;
        wr_x       = wx_q[XW-1:0];
        wr_y       = wy_q;
      end
      kill = broken;
    end else if (!out_active_q) begin
      if (cam_valid_i && cam_frame_start_i) begin
        if (enable_i) begin
          rect_ready = 1'b1;
          start      = 1'b1;
        end else begin
          pt = 1'b1;
        end
      end else begin
        rect_ready = 1'b1;  // garbage while idle: taken, dropped
      end
    end
  end

  assign frame_taken = start || (pt && cam_valid_i && cam_frame_start_i && out_ready_i);

  // ---- Output side: issue counters --------------------------------------------------------
  logic          issue_done_q;
  logic [XW-1:0] ix_q;
  logic [YW-1:0] iy_q;
  logic          issue;
  logic          out_valid_q;
  logic          out_last_q;
  logic          v1_q, v2_q, v3_q, v4_q, v5_q;
  logic          eol3_q;

  logic          adv_f;  // the front (stages 0 to 3) advances
  assign issue = adv_f && out_active_q && !issue_done_q;
  assign adv_o = !out_valid_q || out_ready_i;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      pass_q       <= 1'b1;
      in_rect_q    <= 1'b0;
      out_active_q <= 1'b0;
      wx_q         <= '0;
      wy_q         <= '0;
      rows_done_q  <= '0;
      rd_y_q       <= '0;
      active_q     <= 1'b0;
      pending_q    <= 1'b0;
      sync_lost_q  <= 1'b0;
      issue_done_q <= 1'b0;
      ix_q         <= '0;
      iy_q         <= '0;
    end else begin
      sync_lost_q <= broken;
      pending_q   <= (pending_q && !frame_taken) || map_swap_i;
      if (frame_taken && pending_q) active_q <= !active_q;
      if (pt && cam_valid_i && cam_frame_start_i && out_ready_i) pass_q <= 1'b1;
      if (start) begin
        pass_q       <= 1'b0;
        in_rect_q    <= 1'b1;
        out_active_q <= 1'b1;
        wx_q         <= XB'(1);
        wy_q         <= '0;
        rows_done_q  <= '0;
        rd_y_q       <= '0;
        issue_done_q <= 1'b0;
        ix_q         <= '0;
        iy_q         <= '0;
      end else if (kill) begin
        in_rect_q    <= 1'b0;
        out_active_q <= 1'b0;
      end else begin
        if (accept) begin
          wx_q <= XB'(wr_x) + XB'(1);
          wy_q <= wr_y;
          if (wr_x == XW'(Width - 1)) begin
            rows_done_q <= rows_done_q + RW'(1);
            if (wr_y == YW'(Height - 1)) in_rect_q <= 1'b0;  // the frame is in
          end
        end
        if (issue) begin
          if (ix_q == XW'(Width - 1)) begin
            ix_q <= '0;
            iy_q <= iy_q + YW'(1);
            if (iy_q == YW'(Height - 1)) issue_done_q <= 1'b1;
          end else begin
            ix_q <= ix_q + XW'(1);
          end
        end
        if (adv_f && v3_q && eol3_q) rd_y_q <= rd_y_q + RW'(1);
        if (out_valid_q && out_ready_i && out_last_q) out_active_q <= 1'b0;
      end
    end
  end

  // ---- Map RAM: 4 banks {gy[0], gx[0]}, 64-bit words, byte writes, both buffers ------------
  logic [LaneBits-1:0]        mw_lane;
  logic [RowNodeBits-1:0]     mw_gx;
  logic [GyFieldBits-1:0]     mw_gy;
  logic                       mw_in_grid;
  logic [MapBankAddrBits-1:0] mw_addr;
  assign mw_lane    = map_addr_i[LaneBits-1:0];
  assign mw_gx      = map_addr_i[LaneBits+:RowNodeBits];
  assign mw_gy      = map_addr_i[MapAddrBits-1:LaneBits+RowNodeBits];
  assign mw_in_grid = {1'b0, mw_gx} < (RowNodeBits + 1)'(GridCols)
                      && {1'b0, mw_gy} < (GyFieldBits + 1)'(GridRows);
  assign mw_addr    = {!active_q, GyhBits'(mw_gy >> 1), GxhBits'(mw_gx >> 1)};

  // Issue: the cell's nodes. Bank column parity p holds node column gx + (p != gx[0]); its
  // half index is (gx + 1) >> 1 for p = 0 and gx >> 1 for p = 1 (rows alike).
  logic [XW-GS-1:0] i_gx;
  logic [YW-GS-1:0] i_gy;
  logic [XW-GS:0]   i_gx1;
  logic [YW-GS:0]   i_gy1;
  assign i_gx  = ix_q[XW-1:GS];
  assign i_gy  = iy_q[YW-1:GS];
  assign i_gx1 = {1'b0, i_gx} + 1'b1;
  assign i_gy1 = {1'b0, i_gy} + 1'b1;

  logic [4*NodeBits-1:0] m1;  // bank {py, px} read data (stage 1), bank b at b * NodeBits
  for (genvar b = 0; b < 4; b++) begin : g_map_bank
    localparam integer MapPx = b % 2;
    localparam integer MapPy = b / 2;
    logic [NodeBits-1:0] map_mem [MapBankDepth];
    logic [NodeBits-1:0] map_rd_q;
    logic [GxhBits-1:0]  map_rd_gxh;
    logic [GyhBits-1:0]  map_rd_gyh;
    logic                map_we;
    assign map_rd_gxh = (MapPx == 0) ? GxhBits'(i_gx1 >> 1) : GxhBits'(i_gx >> 1);
    assign map_rd_gyh = (MapPy == 0) ? GyhBits'(i_gy1 >> 1) : GyhBits'(i_gy >> 1);
    assign map_we     = map_wr_i && mw_in_grid && mw_gx[0] == MapPx[0] && mw_gy[0] == MapPy[0];
    always_ff @(posedge clk_i) begin
      for (int k = 0; k < STEREO_RECT_MAP_NODE_BYTES; k++)
        if (map_we && mw_lane == LaneBits'(k)) map_mem[mw_addr][8*k+:8] <= map_wdata_i;
      if (adv_f) map_rd_q <= map_mem[{active_q, map_rd_gyh, map_rd_gxh}];
    end
    assign m1[b*NodeBits+:NodeBits] = map_rd_q;
  end

  // ---- Stage 1: rect_source's rows, top = 16 n00 + fx (n10 - n00) -------------------------
  logic [GS-1:0] fx1_q, fy1_q;
  logic          gx0_1_q, gy0_1_q;
  logic [YW-1:0] y1_q;
  logic          x0_1_q, y0_1_q, eol1_q, last1_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      v1_q        <= 1'b0;
      v2_q        <= 1'b0;
      v3_q        <= 1'b0;
      v4_q        <= 1'b0;
      v5_q        <= 1'b0;
      out_valid_q <= 1'b0;
    end else if (kill || start) begin
      v1_q        <= 1'b0;
      v2_q        <= 1'b0;
      v3_q        <= 1'b0;
      v4_q        <= 1'b0;
      v5_q        <= 1'b0;
      out_valid_q <= 1'b0;
    end else if (adv_o) begin
      if (adv_f) begin
        v1_q <= issue;
        v2_q <= v1_q;
        v3_q <= v2_q;
      end
      v4_q        <= v3_q && adv_f;  // a bubble while stage 3 waits for its rows
      v5_q        <= v4_q;
      out_valid_q <= v5_q;
    end
  end

  always_ff @(posedge clk_i) begin
    if (adv_f) begin
      fx1_q   <= ix_q[GS-1:0];
      fy1_q   <= iy_q[GS-1:0];
      gx0_1_q <= ix_q[GS];
      gy0_1_q <= iy_q[GS];
      y1_q    <= iy_q;
      x0_1_q  <= ix_q == '0;
      y0_1_q  <= iy_q == '0;
      eol1_q  <= ix_q == XW'(Width - 1);
      last1_q <= ix_q == XW'(Width - 1) && iy_q == YW'(Height - 1);
    end
  end

  logic [NodeBits-1:0] n00, n10, n01, n11;
  assign n00 = m1[{gy0_1_q, gx0_1_q}*NodeBits+:NodeBits];
  assign n10 = m1[{gy0_1_q, !gx0_1_q}*NodeBits+:NodeBits];
  assign n01 = m1[{!gy0_1_q, gx0_1_q}*NodeBits+:NodeBits];
  assign n11 = m1[{!gy0_1_q, !gx0_1_q}*NodeBits+:NodeBits];

  logic [4*TW-1:0] top1, bot1;  // coordinate c at c * TW
  for (genvar c = 0; c < 4; c++) begin : g_src_rows  // left sx, left sy, right sx, right sy
    // Sign extension by replication (Yosys 0.23 does not sign-extend N'(signed)).
    logic signed [TW-1:0] s1_e00, s1_e10, s1_e01, s1_e11, s1_fx, s1_top, s1_bot;
    assign s1_e00 = {{(TW - CB){n00[CB*c+CB-1]}}, n00[CB*c+:CB]};
    assign s1_e10 = {{(TW - CB){n10[CB*c+CB-1]}}, n10[CB*c+:CB]};
    assign s1_e01 = {{(TW - CB){n01[CB*c+CB-1]}}, n01[CB*c+:CB]};
    assign s1_e11 = {{(TW - CB){n11[CB*c+CB-1]}}, n11[CB*c+:CB]};
    assign s1_fx  = {{(TW - GS){1'b0}}, fx1_q};
    assign s1_top = (s1_e00 <<< GS) + s1_fx * (s1_e10 - s1_e00);
    assign s1_bot = (s1_e01 <<< GS) + s1_fx * (s1_e11 - s1_e01);
    assign top1[c*TW+:TW] = s1_top;
    assign bot1[c*TW+:TW] = s1_bot;
  end

  // ---- Stage 2: s = (16 top + fy (bottom - top) + 128) >> 8 ---------------------------------
  logic [4*TW-1:0] top2_q, bot2_q;
  logic [GS-1:0]   fy2_q;
  logic [YW-1:0]   y2_q;
  logic            x0_2_q, y0_2_q, eol2_q, last2_q;
  always_ff @(posedge clk_i) begin
    if (adv_f) begin
      top2_q  <= top1;
      bot2_q  <= bot1;
      fy2_q   <= fy1_q;
      y2_q    <= y1_q;
      x0_2_q  <= x0_1_q;
      y0_2_q  <= y0_1_q;
      eol2_q  <= eol1_q;
      last2_q <= last1_q;
    end
  end

  logic [4*CB-1:0] s2;  // coordinate c at c * CB
  for (genvar c = 0; c < 4; c++) begin : g_src_sum
    logic signed [SW-1:0] s2_top, s2_bot, s2_fy, s2_sum;
    logic                 unused_s2_sum;
    assign s2_top = {{(SW - TW){top2_q[c*TW+TW-1]}}, top2_q[c*TW+:TW]};
    assign s2_bot = {{(SW - TW){bot2_q[c*TW+TW-1]}}, bot2_q[c*TW+:TW]};
    assign s2_fy  = {{(SW - GS){1'b0}}, fy2_q};
    assign s2_sum = (s2_top <<< GS) + s2_fy * (s2_bot - s2_top) + SW'(1 << (2 * GS - 1));
    // A convex combination of int16 nodes: the coordinate fits CB bits.
    assign s2[c*CB+:CB] = s2_sum[2*GS+:CB];
    assign unused_s2_sum = ^{s2_sum[2*GS-1:0], s2_sum[SW-1:2*GS+CB]};
  end

  // ---- Stage 3: clamps, band read -----------------------------------------------------------
  logic [4*CB-1:0] s3_q;
  logic [YW-1:0]   y3_q;
  logic            x0_3_q, y0_3_q, last3_q;
  always_ff @(posedge clk_i) begin
    if (adv_f) begin
      s3_q    <= s2;
      y3_q    <= y2_q;
      x0_3_q  <= x0_2_q;
      y0_3_q  <= y0_2_q;
      eol3_q  <= eol2_q;
      last3_q <= last2_q;
    end
  end

  // Stage 3 reads the band once input rows 0 .. min(y + Reach, Height - 1) are complete; the
  // front waits for that, the output side drains meanwhile.
  logic [RW-1:0] rows_needed;
  assign rows_needed = (RW'(y3_q) + RW'(Reach + 1) > RW'(Height)) ? RW'(Height)
                                                                  : RW'(y3_q) + RW'(Reach + 1);
  assign adv_f = adv_o && (!v3_q || rows_done_q >= rows_needed);

  // The band of row y: lo = max(0, y - Reach), hi = min(Height - 1, y + Reach).
  logic [YW-1:0] band_lo, band_hi;
  assign band_lo = (RW'(y3_q) < RW'(Reach)) ? '0 : y3_q - YW'(Reach);
  assign band_hi = (RW'(y3_q) + RW'(Reach) > RW'(Height - 1)) ? YW'(Height - 1)
                                                              : y3_q + YW'(Reach);

  // Clamp of a signed IW-bit whole coordinate to lo .. hi (unsigned, below 2^IM).
  function automatic logic [IM-1:0] clamp_c(input logic [IW-1:0] v, input logic [IM-1:0] lo,
                                            input logic [IM-1:0] hi);
    if (v[IW-1] || v[IM-1:0] < lo) clamp_c = lo;
    else if (v[IM-1:0] > hi) clamp_c = hi;
    else clamp_c = v[IM-1:0];
  endfunction

  logic [15:0] cam_pix;  // camera k at 8 k
  assign cam_pix = {cam_right_i, cam_left_i};

  logic [2*FB-1:0] wx4, wy4;  // camera k at k * FB
  logic [7:0]      sel4;      // camera k at 4 k: {r1[0], r0[0], c1[0], c0[0]}
  logic [63:0]     b4;        // band bank {py, px} read data, camera k bank b at 32 k + 8 b
  for (genvar k = 0; k < 2; k++) begin : g_cam
    logic [IW-1:0] xi, xi1, yi, yi1;
    logic [IM-1:0] c0, c1, r0, r1;
    logic [IM-1:0] col0, col1, row0, row1;
    logic [FB-1:0] s4_wx_q, s4_wy_q;  // sample weights
    logic [3:0]    s4_sel_q;
    logic [CB-1:0] sx, sy;
    assign sx  = s3_q[2*k*CB+:CB];
    assign sy  = s3_q[(2*k+1)*CB+:CB];
    assign xi  = {sx[CB-1], sx[CB-1:FB]};
    assign yi  = {sy[CB-1], sy[CB-1:FB]};
    assign xi1 = xi + IW'(1);
    assign yi1 = yi + IW'(1);
    assign c0 = clamp_c(xi, '0, IM'(Width - 1));
    assign c1 = clamp_c(xi1, '0, IM'(Width - 1));
    assign r0 = clamp_c(yi, IM'(band_lo), IM'(band_hi));
    assign r1 = clamp_c(yi1, IM'(band_lo), IM'(band_hi));
    // Bank parity p reads whichever of c0, c1 has parity p (c0 when both are one column).
    assign col0 = c0[0] ? c1 : c0;
    assign col1 = c0[0] ? c0 : c1;
    assign row0 = r0[0] ? r1 : r0;
    assign row1 = r0[0] ? r0 : r1;

    always_ff @(posedge clk_i) begin
      if (adv_f) begin
        s4_wx_q  <= sx[FB-1:0];
        s4_wy_q  <= sy[FB-1:0];
        s4_sel_q <= {r1[0], r0[0], c1[0], c0[0]};
      end
    end
    assign wx4[k*FB+:FB] = s4_wx_q;
    assign wy4[k*FB+:FB] = s4_wy_q;
    assign sel4[4*k+:4]  = s4_sel_q;

    for (genvar b = 0; b < 4; b++) begin : g_band_bank
      localparam integer BandPx = b % 2;
      localparam integer BandPy = b / 2;
      logic [7:0]              band_mem [BandDepth];
      logic [IM-1:0]           band_col, band_row;
      logic [7:0]              band_rd_q;
      logic [BandAddrBits-1:0] band_raddr;
      logic [BandAddrBits-1:0] band_waddr;
      logic                    band_we;
      logic                    unused_band_addr;
      assign band_col   = (BandPx == 0) ? col0 : col1;
      assign band_row   = (BandPy == 0) ? row0 : row1;
      assign band_raddr = {ColhBits'(band_col >> 1), band_row[SlotBits-1:1]};
      assign band_waddr = {ColhBits'(wr_x >> 1), wr_y[SlotBits-1:1]};
      assign band_we    = (start || accept) && wr_x[0] == BandPx[0] && wr_y[0] == BandPy[0];
      assign unused_band_addr = ^{band_col, band_row};
      always_ff @(posedge clk_i) begin
        if (band_we) band_mem[band_waddr] <= cam_pix[8*k+:8];
        if (adv_f) band_rd_q <= band_mem[band_raddr];
      end
      assign b4[32*k+8*b+:8] = band_rd_q;
    end
  end

  // ---- Stage 4: rect_sample's rows, top = (64 - wx) p00 + wx p10 -----------------------------
  logic x0_4_q, y0_4_q, last4_q;
  always_ff @(posedge clk_i) begin
    if (adv_f) begin
      x0_4_q  <= x0_3_q;
      y0_4_q  <= y0_3_q;
      last4_q <= last3_q;
    end
  end

  logic [2*PW-1:0] ptop4, pbot4;  // camera k at k * PW
  for (genvar k = 0; k < 2; k++) begin : g_sample_rows
    logic [7:0]    s4_p00, s4_p10, s4_p01, s4_p11;
    logic [PW-1:0] s4_wx, s4_wx_c, s4_top, s4_bot;
    logic [3:0]    s4_sel;
    logic [31:0]   s4_bank;
    assign s4_sel  = sel4[4*k+:4];
    assign s4_bank = b4[32*k+:32];
    assign s4_p00  = s4_bank[{s4_sel[2], s4_sel[0]}*8+:8];
    assign s4_p10  = s4_bank[{s4_sel[2], s4_sel[1]}*8+:8];
    assign s4_p01  = s4_bank[{s4_sel[3], s4_sel[0]}*8+:8];
    assign s4_p11  = s4_bank[{s4_sel[3], s4_sel[1]}*8+:8];
    // Unsigned, as written in rect_sample (the weights and pixels are never negative).
    assign s4_wx   = {{(PW - FB){1'b0}}, wx4[k*FB+:FB]};
    assign s4_wx_c = PW'(1 << FB) - s4_wx;
    assign s4_top  = s4_wx_c * {{(PW - 8){1'b0}}, s4_p00} + s4_wx * {{(PW - 8){1'b0}}, s4_p10};
    assign s4_bot  = s4_wx_c * {{(PW - 8){1'b0}}, s4_p01} + s4_wx * {{(PW - 8){1'b0}}, s4_p11};
    assign ptop4[k*PW+:PW] = s4_top;
    assign pbot4[k*PW+:PW] = s4_bot;
  end

  // ---- Stage 5: out = ((64 - wy) top + wy bottom + 2048) >> 12 ------------------------------
  logic [2*PW-1:0] ptop5_q, pbot5_q;
  logic [2*FB-1:0] wy5_q;
  logic            x0_5_q, y0_5_q, last5_q;
  always_ff @(posedge clk_i) begin
    if (adv_o) begin
      ptop5_q <= ptop4;
      pbot5_q <= pbot4;
      wy5_q   <= wy4;
      x0_5_q  <= x0_4_q;
      y0_5_q  <= y0_4_q;
      last5_q <= last4_q;
    end
  end

  logic [15:0] pix5;  // camera k at 8 k
  for (genvar k = 0; k < 2; k++) begin : g_sample_sum
    logic [QW-1:0] s5_top, s5_bot, s5_wy, s5_wy_c, s5_sum;
    logic          unused_s5_sum;
    assign s5_top  = {{(QW - PW){1'b0}}, ptop5_q[k*PW+:PW]};
    assign s5_bot  = {{(QW - PW){1'b0}}, pbot5_q[k*PW+:PW]};
    assign s5_wy   = {{(QW - FB){1'b0}}, wy5_q[k*FB+:FB]};
    assign s5_wy_c = QW'(1 << FB) - s5_wy;
    assign s5_sum  = s5_wy_c * s5_top + s5_wy * s5_bot + QW'(1 << (2 * FB - 1));
    assign pix5[8*k+:8] = s5_sum[2*FB+:8];  // <= 255 (rect_sample)
    assign unused_s5_sum = ^{s5_sum[2*FB-1:0], s5_sum[QW-1:2*FB+8]};
  end

  // ---- Stage 6: output register ---------------------------------------------------------------
  logic       out_fs_q, out_ls_q;
  logic [7:0] out_left_q, out_right_q;
  always_ff @(posedge clk_i) begin
    if (adv_o) begin
      out_fs_q    <= x0_5_q && y0_5_q;
      out_ls_q    <= x0_5_q && !y0_5_q;
      out_last_q  <= last5_q;
      out_left_q  <= pix5[7:0];
      out_right_q <= pix5[15:8];
    end
  end

  assign out_valid_o        = pt ? cam_valid_i : out_valid_q;
  assign out_frame_start_o  = pt ? cam_frame_start_i : out_fs_q;
  assign out_line_start_o   = pt ? cam_line_start_i : out_ls_q;
  assign out_left_o         = pt ? cam_left_i : out_left_q;
  assign out_right_o        = pt ? cam_right_i : out_right_q;
  assign cam_ready_o        = pt ? out_ready_i : rect_ready;
  assign map_swap_pending_o = pending_q;
  assign map_active_o       = active_q;
  assign sync_lost_o        = sync_lost_q;

  logic unused_rect;
  assign unused_rect = ^{mw_gx, mw_gy};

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
  // The map pointer's node is inside the grid's banks (its half indices fit, no alias of
  // another node), and a rectified pixel offered and not taken stays, unchanged, until taken
  // (unless the frame is dropped or a new one starts).
  logic        held_q;
  logic [17:0] held_pixel_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) held_q <= 1'b0;
    else held_q <= !pt && out_valid_q && !out_ready_i && !kill && !start;
  end
  always_ff @(posedge clk_i) held_pixel_q <= {out_fs_q, out_ls_q, out_left_q, out_right_q};
  a_map_node: assert property (@(posedge clk_i) disable iff (!checks_on_q) !(map_wr_i && mw_in_grid)
      || ((32'(mw_gx) >> 1) < (GridCols + 1) / 2 && (32'(mw_gy) >> 1) < (GridRows + 1) / 2));
  a_out_held: assert property (@(posedge clk_i) disable iff (!checks_on_q) !held_q
      || (out_valid_q && {out_fs_q, out_ls_q, out_left_q, out_right_q} == held_pixel_q));
`endif
endmodule
