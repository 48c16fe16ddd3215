// SPDX-License-Identifier: Apache-2.0
// Camera-side input: registers the left/right luma pair with its frame and line markers, checks
// the frame geometry, and hands the core one element per pass of each pixel.
//
// Camera protocol: a pixel is transferred on a rising edge where cam_valid_i && cam_ready_o.
// cam_frame_start_i marks the first pixel of a frame (a line start too), cam_line_start_i the
// first pixel of every other line. Pauses (cam_valid_i low) may come anywhere. With Passes > 1
// (fewer matching units than disparities) each pixel occupies Passes clocks and cam_ready_o is
// low in between: the camera holds its pixel until it is taken (a sensor that cannot wait needs
// a FIFO in front of a reduced engine). With Passes = 1 cam_ready_o is always high.
//
// Geometry: Height lines of Width pixels. A frame start while a frame is incomplete, a line start
// before Width pixels or after the last line, or a pixel beyond Width abandons the frame:
// flush_o clears the datapath and nothing is accepted until the next frame start (which, if it
// is what cut the frame short, begins the new frame at once); sync_lost_o pulses. Frames start
// only while enable_i; soft_reset_i abandons the frame like an error.
//
// Outputs are registered: el_* describe the element of this clock; frame_start_o comes with the
// first element of a frame, flush_o with (at the latest) the first element after the error, and
// drops everything older. el_tag_o alternates per frame (the core's parameter bank).
module stereo_input_sync #(
  parameter integer Width = 352,
  parameter integer Height = 288,
  parameter integer Passes = 1,
  localparam integer XBits = $clog2(Width + 1),
  localparam integer YBits = $clog2(Height),
  localparam integer PassBits = (Passes > 1) ? $clog2(Passes) : 1
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  input  logic                enable_i,
  input  logic                soft_reset_i,
  input  logic                cam_valid_i,
  input  logic                cam_frame_start_i,
  input  logic                cam_line_start_i,
  input  logic [7:0]          cam_left_i,
  input  logic [7:0]          cam_right_i,
  output logic                cam_ready_o,
  output logic                el_valid_o,
  output logic [XBits-1:0]    el_x_o,
  output logic [YBits-1:0]    el_y_o,
  output logic [PassBits-1:0] el_pass_o,
  output logic                el_first_pass_o,
  output logic                el_last_pass_o,
  output logic                el_tag_o,
  output logic [7:0]          el_left_o,
  output logic [7:0]          el_right_o,
  output logic                frame_start_o,
  output logic                frame_done_o,
  output logic                flush_o,
  output logic                in_frame_o,
  output logic                sync_lost_o
);
  localparam logic [PassBits-1:0] LastPass = PassBits'(Passes - 1);

  // ---- Input register and pass sequencer ------------------------------------------------------
  logic                hold_valid_q;  // a pixel is held; pass_q is the pass it is in
  logic [PassBits-1:0] pass_q;
  logic                fs_q;
  logic                ls_q;
  logic [7:0]          left_q;
  logic [7:0]          right_q;
  logic                ready;
  logic                take;

  assign ready = !hold_valid_q || pass_q == LastPass;
  assign take  = cam_valid_i && ready;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      hold_valid_q <= 1'b0;
      pass_q       <= '0;
    end else if (ready) begin
      hold_valid_q <= cam_valid_i;
      pass_q       <= '0;
    end else begin
      pass_q <= pass_q + PassBits'(1);
    end
  end

  always_ff @(posedge clk_i) begin
    if (take) begin
      fs_q    <= cam_frame_start_i;
      ls_q    <= cam_line_start_i;
      left_q  <= cam_left_i;
      right_q <= cam_right_i;
    end
  end

  // ---- Geometry check, once per pixel (its first pass) ---------------------------------------
  logic             in_frame_q;
  logic [XBits-1:0] x_q;  // pixels of the current line accepted so far
  logic [YBits-1:0] y_q;  // current line
  logic             tag_q;
  logic             first;
  logic             start_d;
  logic             error_d;
  logic             accept_d;
  logic             in_frame_d;
  logic [XBits-1:0] x_d;
  logic [YBits-1:0] y_d;
  logic [XBits-1:0] el_x_d;
  logic [YBits-1:0] el_y_d;

  assign first = hold_valid_q && pass_q == '0;

  always_comb begin
    start_d    = 1'b0;
    error_d    = 1'b0;
    accept_d   = 1'b0;
    in_frame_d = in_frame_q;
    x_d        = x_q;
    y_d        = y_q;
    el_x_d     = x_q;
    el_y_d     = y_q;
    if (soft_reset_i) begin
      error_d    = in_frame_q;
      in_frame_d = 1'b0;
    end else if (first) begin
      if (fs_q) begin
        // A frame start cuts short any frame in progress, then begins a new one.
        error_d    = in_frame_q;
        start_d    = enable_i;
        accept_d   = enable_i;
        in_frame_d = enable_i;
        el_x_d     = '0;
        el_y_d     = '0;
        x_d        = XBits'(1);
        y_d        = '0;
      end else if (in_frame_q) begin
        if (ls_q) begin
          if (x_q != XBits'(Width) || y_q == YBits'(Height - 1)) begin
            error_d    = 1'b1;
            in_frame_d = 1'b0;
          end else begin
            accept_d = 1'b1;
            el_x_d   = '0;
            el_y_d   = y_q + YBits'(1);
            x_d      = XBits'(1);
            y_d      = y_q + YBits'(1);
          end
        end else if (x_q == XBits'(Width)) begin
          error_d    = 1'b1;
          in_frame_d = 1'b0;
        end else begin
          accept_d = 1'b1;
          x_d      = x_q + XBits'(1);
        end
      end
    end
    // The last pixel of the last line completes the frame.
    if (accept_d && el_x_d == XBits'(Width - 1) && el_y_d == YBits'(Height - 1)) in_frame_d = 1'b0;
  end

  // Later passes of an accepted pixel follow it, unless the frame is abandoned meanwhile.
  logic accepted_q;  // the held pixel was accepted (for its passes after the first)
  logic kill;
  logic el_valid_d;
  assign kill = soft_reset_i || error_d;
  assign el_valid_d = first ? accept_d : (hold_valid_q && accepted_q && !kill);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      in_frame_q    <= 1'b0;
      x_q           <= '0;
      y_q           <= '0;
      tag_q         <= 1'b0;
      accepted_q    <= 1'b0;
      el_valid_o    <= 1'b0;
      frame_start_o <= 1'b0;
      frame_done_o  <= 1'b0;
      flush_o       <= 1'b0;
      sync_lost_o   <= 1'b0;
    end else begin
      in_frame_q    <= in_frame_d;
      x_q           <= x_d;
      y_q           <= y_d;
      if (start_d) tag_q <= !tag_q;
      if (first) accepted_q <= accept_d;
      else if (kill) accepted_q <= 1'b0;
      el_valid_o    <= el_valid_d;
      frame_start_o <= start_d;
      frame_done_o  <= first && accept_d && !in_frame_d;
      flush_o       <= error_d || soft_reset_i;
      sync_lost_o   <= error_d && !soft_reset_i;
    end
  end

  always_ff @(posedge clk_i) begin
    if (first) begin
      el_x_o <= el_x_d;
      el_y_o <= el_y_d;
    end
    el_pass_o       <= pass_q;
    el_first_pass_o <= pass_q == '0;
    el_last_pass_o  <= pass_q == LastPass;
    el_tag_o        <= start_d ? !tag_q : tag_q;
    el_left_o       <= left_q;
    el_right_o      <= right_q;
  end

  assign cam_ready_o = ready;
  assign in_frame_o  = in_frame_q;
endmodule
