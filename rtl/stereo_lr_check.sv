// SPDX-License-Identifier: Apache-2.0
// Stage 5 of hls_cpp/README.md: the right view's best unit at the match of every left pixel,
// computed from the left pixels' own costs (a diagonal of the cost volume), and the delay that
// lets each left pixel wait for it.
//
// Steps: one per element of the stream (every input pixel of every frame, computed or not, in
// raster order) and, after a frame's last pixel, drain steps (step_i with no element,
// costs_i all STEREO_COST_NONE). At a step, unit u of the left pixel t gives the cost of the
// right pixel t - u (units relative to DISP_OFFSET; a unit outside the pixel's searched range
// gives STEREO_COST_NONE). Slot u of the chain holds the running minimum (cost, unit) of right
// pixel t - u:
//   slot'[0] = (cost_0, 0)        slot'[u] = cost_u < slot[u-1].cost ? (cost_u, u) : slot[u-1]
// so the lower unit wins ties, and a right pixel is complete once it has left slot 63 (no
// unit above 63). Completed units enter a 63-deep history: after step s, right_view[k] (slot
// 63, then the history) is the right best unit of pixel s - 63 - k. A left entry pushed at step
// t leaves the 64-deep delay at step t + 64, when right_view[best_u] is the right view's best
// at t - best_u, complete (its last unit came from pixel t - best_u + 63 at the latest). Rows
// need no care: a unit whose right pixel lies in another row is outside the left pixel's range
// (d <= x - q), so it never enters a slot.
//
// Outputs register the leaving entry: 1 rising edge after its step. flush_i empties the delay.
// The chain and history are data (no reset): every slot is written with a pixel's first unit
// before any unit compares with it.
module stereo_lr_check (
  clk_i,
  rst_ni,
  flush_i,
  step_i,
  costs_i,
  in_valid_i,
  in_best_u_i,
  in_data_i,
  out_valid_o,
  out_right_u_o,
  out_data_o
);
`include "stereo_fixed_point.vh"
  parameter integer NumUnits = 64;
  parameter integer DataBits = 1;
  localparam integer CostBits = STEREO_COST_BITS;
  localparam integer UB = $clog2(NumUnits);

  input  logic                         clk_i;
  input  logic                         rst_ni;
  input  logic                         flush_i;
  input  logic                         step_i;
  input  logic [NumUnits*CostBits-1:0] costs_i;
  input  logic                         in_valid_i;
  input  logic [UB-1:0]                in_best_u_i;
  input  logic [DataBits-1:0]          in_data_i;
  output logic                         out_valid_o;
  output logic [UB-1:0]                out_right_u_o;
  output logic [DataBits-1:0]          out_data_o;

  // ---- Chain of running minima and the history of completed right pixels -----------------------
  logic [CostBits-1:0] slot_cost_q [NumUnits];
  logic [UB-1:0]       slot_u_q    [NumUnits];
  logic [UB-1:0]       hist_u_q    [NumUnits-1];
  logic [UB-1:0]       right_view  [NumUnits];

  // Next slots, flat (slot u in [u*bits +: bits]).
  logic [NumUnits*CostBits-1:0] slot_cost_d;
  logic [NumUnits*UB-1:0]       slot_u_d;

  always_comb begin
    slot_cost_d[CostBits-1:0] = costs_i[CostBits-1:0];
    slot_u_d[UB-1:0]          = '0;
    for (int u = 1; u < NumUnits; u++) begin
      slot_cost_d[u*CostBits+:CostBits] = slot_cost_q[u-1];
      slot_u_d[u*UB+:UB]                = slot_u_q[u-1];
      if (costs_i[u*CostBits+:CostBits] < slot_cost_q[u-1]) begin
        slot_cost_d[u*CostBits+:CostBits] = costs_i[u*CostBits+:CostBits];
        slot_u_d[u*UB+:UB]                = UB'(u);
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (step_i) begin
      for (int u = 0; u < NumUnits; u++) begin
        slot_cost_q[u] <= slot_cost_d[u*CostBits+:CostBits];
        slot_u_q[u]    <= slot_u_d[u*UB+:UB];
      end
      hist_u_q[0] <= slot_u_q[NumUnits-1];
      for (int k = 1; k < NumUnits - 1; k++) hist_u_q[k] <= hist_u_q[k-1];
    end
  end

  always_comb begin
    right_view[0] = slot_u_q[NumUnits-1];
    for (int k = 1; k < NumUnits; k++) right_view[k] = hist_u_q[k-1];
  end

  // ---- Delay of the left entries --------------------------------------------------------------
  logic [NumUnits-1:0] dly_valid_q;
  logic [UB-1:0]       dly_u_q    [NumUnits];
  logic [DataBits-1:0] dly_data_q [NumUnits];

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) dly_valid_q <= '0;
    else if (flush_i) dly_valid_q <= '0;
    else if (step_i) dly_valid_q <= {dly_valid_q[NumUnits-2:0], in_valid_i};
  end

  always_ff @(posedge clk_i) begin
    if (step_i) begin
      dly_u_q[0]    <= in_best_u_i;
      dly_data_q[0] <= in_data_i;
      for (int k = 1; k < NumUnits; k++) begin
        dly_u_q[k]    <= dly_u_q[k-1];
        dly_data_q[k] <= dly_data_q[k-1];
      end
    end
  end

  // ---- Leaving entry ----------------------------------------------------------------------------
  logic                out_valid_q;
  logic [UB-1:0]       out_right_u_q;
  logic [DataBits-1:0] out_data_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) out_valid_q <= 1'b0;
    else out_valid_q <= step_i && !flush_i && dly_valid_q[NumUnits-1];
  end

  always_ff @(posedge clk_i) begin
    if (step_i) begin
      out_right_u_q <= right_view[dly_u_q[NumUnits-1]];
      out_data_q    <= dly_data_q[NumUnits-1];
    end
  end

  assign out_valid_o   = out_valid_q;
  assign out_right_u_o = out_right_u_q;
  assign out_data_o    = out_data_q;
endmodule
