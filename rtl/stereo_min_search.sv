// SPDX-License-Identifier: Apache-2.0
// Stage 3 of hls_cpp/README.md: over the costs of one pixel's units (a unit outside the searched
// range holds STEREO_COST_NONE, which no real cost reaches), the best unit (the smallest index
// of the smallest cost), its neighbours' costs and the second candidate: the smallest cost of a
// unit at least 2 from the best (STEREO_COST_NONE when there is none).
//
//   edge 1   minimum tree over (cost, index), the lower index kept on ties
//   edge 2   the units within 1 of the best masked out, minimum tree over the costs; the
//            neighbours (STEREO_COST_NONE past either end)
// Outputs 2 rising edges after the input; costs_o is the input delayed alongside (for the
// left-right check). user_i rides along.
module stereo_min_search (
  clk_i,
  rst_ni,
  flush_i,
  valid_i,
  costs_i,
  user_i,
  valid_o,
  best_o,
  best_u_o,
  minus_o,
  plus_o,
  second_o,
  costs_o,
  user_o
);
`include "stereo_fixed_point.vh"
  parameter integer NumUnits = 64;
  parameter integer UserBits = 1;
  localparam integer CostBits = STEREO_COST_BITS;
  localparam integer UB = $clog2(NumUnits);
  localparam logic [CostBits-1:0] None = CostBits'(STEREO_COST_NONE);

  input  logic                         clk_i;
  input  logic                         rst_ni;
  input  logic                         flush_i;
  input  logic                         valid_i;
  input  logic [NumUnits*CostBits-1:0] costs_i;
  input  logic [UserBits-1:0]          user_i;
  output logic                         valid_o;
  output logic [CostBits-1:0]          best_o;
  output logic [UB-1:0]                best_u_o;
  output logic [CostBits-1:0]          minus_o;
  output logic [CostBits-1:0]          plus_o;
  output logic [CostBits-1:0]          second_o;
  output logic [NumUnits*CostBits-1:0] costs_o;
  output logic [UserBits-1:0]          user_o;

  // ---- Edge 1: best -------------------------------------------------------------------------
  logic [CostBits-1:0] best_d;
  logic [UB-1:0]       best_u_d;

  // The trees work in place on flat vectors: level n merges pairs (2i, 2i+1) into i, the right
  // one only when strictly lower.
  logic [NumUnits*CostBits-1:0] bt_c;
  logic [NumUnits*UB-1:0]       bt_u;

  always_comb begin
    bt_c = costs_i;
    for (int i = 0; i < NumUnits; i++) bt_u[i*UB+:UB] = UB'(i);
    for (int n = NumUnits / 2; n >= 1; n = n / 2) begin
      for (int i = 0; i < n; i++) begin
        if (bt_c[(2*i+1)*CostBits+:CostBits] < bt_c[2*i*CostBits+:CostBits]) begin
          bt_c[i*CostBits+:CostBits] = bt_c[(2*i+1)*CostBits+:CostBits];
          bt_u[i*UB+:UB]             = bt_u[(2*i+1)*UB+:UB];
        end else begin
          bt_c[i*CostBits+:CostBits] = bt_c[2*i*CostBits+:CostBits];
          bt_u[i*UB+:UB]             = bt_u[2*i*UB+:UB];
        end
      end
    end
    best_d   = bt_c[CostBits-1:0];
    best_u_d = bt_u[UB-1:0];
  end

  logic                         valid1_q;
  logic [NumUnits*CostBits-1:0] costs1_q;
  logic [UserBits-1:0]          user1_q;
  logic [CostBits-1:0]          best1_q;
  logic [UB-1:0]                best_u1_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid1_q <= 1'b0;
    else valid1_q <= valid_i && !flush_i;
  end

  always_ff @(posedge clk_i) begin
    costs1_q  <= costs_i;
    user1_q   <= user_i;
    best1_q   <= best_d;
    best_u1_q <= best_u_d;
  end

  // ---- Edge 2: second candidate and neighbours ------------------------------------------------
  logic [CostBits-1:0] second_d;
  logic [CostBits-1:0] minus_d;
  logic [CostBits-1:0] plus_d;

  logic [NumUnits*CostBits-1:0] st_c;
  logic [UB:0]                  bu1;  // the best unit, one bit wider: best + 1 does not wrap
  assign bu1 = {1'b0, best_u1_q};

  always_comb begin
    st_c = costs1_q;
    for (int i = 0; i < NumUnits; i++) begin
      // |i - best| <= 1: not a second candidate.
      if ((UB + 1)'(i) == bu1 || (UB + 1)'(i + 1) == bu1 || (UB + 1)'(i) == bu1 + 1'b1)
        st_c[i*CostBits+:CostBits] = None;
    end
    for (int n = NumUnits / 2; n >= 1; n = n / 2) begin
      for (int i = 0; i < n; i++) begin
        if (st_c[(2*i+1)*CostBits+:CostBits] < st_c[2*i*CostBits+:CostBits])
          st_c[i*CostBits+:CostBits] = st_c[(2*i+1)*CostBits+:CostBits];
        else
          st_c[i*CostBits+:CostBits] = st_c[2*i*CostBits+:CostBits];
      end
    end
    second_d = st_c[CostBits-1:0];
    minus_d = None;
    plus_d  = None;
    for (int i = 0; i < NumUnits; i++) begin
      if ((UB + 1)'(i + 1) == bu1) minus_d = costs1_q[i*CostBits+:CostBits];
      if ((UB + 1)'(i) == bu1 + 1'b1) plus_d = costs1_q[i*CostBits+:CostBits];
    end
  end

  logic                         valid2_q;
  logic [NumUnits*CostBits-1:0] costs2_q;
  logic [UserBits-1:0]          user2_q;
  logic [CostBits-1:0]          best2_q;
  logic [UB-1:0]                best_u2_q;
  logic [CostBits-1:0]          minus2_q;
  logic [CostBits-1:0]          plus2_q;
  logic [CostBits-1:0]          second2_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid2_q <= 1'b0;
    else valid2_q <= valid1_q && !flush_i;
  end

  always_ff @(posedge clk_i) begin
    costs2_q  <= costs1_q;
    user2_q   <= user1_q;
    best2_q   <= best1_q;
    best_u2_q <= best_u1_q;
    minus2_q  <= minus_d;
    plus2_q   <= plus_d;
    second2_q <= second_d;
  end

  assign valid_o  = valid2_q;
  assign best_o   = best2_q;
  assign best_u_o = best_u2_q;
  assign minus_o  = minus2_q;
  assign plus_o   = plus2_q;
  assign second_o = second2_q;
  assign costs_o  = costs2_q;
  assign user_o   = user2_q;
endmodule
