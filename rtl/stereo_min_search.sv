// SPDX-License-Identifier: Apache-2.0
// Stage 3 of hls_cpp/README.md: over the costs of one pixel's units (a unit outside the searched
// range holds STEREO_COST_NONE, which no real cost reaches), the best unit (the smallest index
// of the smallest cost), its neighbours' costs and the second candidate: the smallest cost of a
// unit at least 2 from the best (STEREO_COST_NONE when there is none).
//
// Two minimum trees of 6 levels (64 units), two levels per clock, so that no path between
// registers compares more than two costs in a row:
//   edges 1-3  the tree over (cost, index), the lower index kept on ties: 64 -> 16 -> 4 -> 1
//   edge 4     the units within 1 of the best masked out, the tree over the costs 64 -> 16;
//              the neighbours (STEREO_COST_NONE past either end) by an indexed select
//   edges 5-6  16 -> 4 -> 1
// Outputs Latency = 6 rising edges after the input; costs_o is the input delayed alongside (for
// the left-right check). user_i rides along.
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
  localparam integer Latency = 6;
  localparam integer CostBits = STEREO_COST_BITS;
  localparam integer UB = $clog2(NumUnits);
  localparam logic [CostBits-1:0] None = CostBits'(STEREO_COST_NONE);
  // The edges' widths: the tree holds N1, N2 candidates after edges 1 and 2 (4 and 5).
  localparam integer N1 = NumUnits / 4;
  localparam integer N2 = NumUnits / 16;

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

  if (NumUnits != 64) begin : g_units_check
    $error("stereo_min_search: the trees are split for NumUnits = 64");
  end

  // ---- The valid bit, the costs and the user bits, delayed alongside ---------------------------
  logic                         valid_q [1:Latency];
  logic [NumUnits*CostBits-1:0] costs_q [1:Latency];
  logic [UserBits-1:0]          user_q  [1:Latency];

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      for (int s = 1; s <= Latency; s++) valid_q[s] <= 1'b0;
    end else begin
      valid_q[1] <= valid_i && !flush_i;
      for (int s = 2; s <= Latency; s++) valid_q[s] <= valid_q[s-1] && !flush_i;
    end
  end

  always_ff @(posedge clk_i) begin
    costs_q[1] <= costs_i;
    user_q[1]  <= user_i;
    for (int s = 2; s <= Latency; s++) begin
      costs_q[s] <= costs_q[s-1];
      user_q[s]  <= user_q[s-1];
    end
  end

  // ---- Edges 1-3: the best ----------------------------------------------------------------------
  // Each edge runs two levels of the tree in place on a flat vector of the candidates it takes:
  // level k merges pairs (2i, 2i+1) into i, the right one only when strictly lower.
  logic [NumUnits*CostBits-1:0] b1_c;
  logic [NumUnits*UB-1:0]       b1_u;
  logic [N1*CostBits-1:0]       b2_c, b1_c_q;
  logic [N1*UB-1:0]             b2_u, b1_u_q;
  logic [N2*CostBits-1:0]       b3_c, b2_c_q;
  logic [N2*UB-1:0]             b3_u, b2_u_q;
  logic [CostBits-1:0]          best3_q;
  logic [UB-1:0]                best_u3_q;

  always_comb begin
    b1_c = costs_i;
    for (int i = 0; i < NumUnits; i++) b1_u[i*UB+:UB] = UB'(i);
    for (int m = NumUnits / 2; m >= N1; m = m / 2) begin
      for (int i = 0; i < m; i++) begin
        if (b1_c[(2*i+1)*CostBits+:CostBits] < b1_c[2*i*CostBits+:CostBits]) begin
          b1_c[i*CostBits+:CostBits] = b1_c[(2*i+1)*CostBits+:CostBits];
          b1_u[i*UB+:UB]             = b1_u[(2*i+1)*UB+:UB];
        end else begin
          b1_c[i*CostBits+:CostBits] = b1_c[2*i*CostBits+:CostBits];
          b1_u[i*UB+:UB]             = b1_u[2*i*UB+:UB];
        end
      end
    end
    b2_c = b1_c_q;
    b2_u = b1_u_q;
    for (int m = N1 / 2; m >= N2; m = m / 2) begin
      for (int i = 0; i < m; i++) begin
        if (b2_c[(2*i+1)*CostBits+:CostBits] < b2_c[2*i*CostBits+:CostBits]) begin
          b2_c[i*CostBits+:CostBits] = b2_c[(2*i+1)*CostBits+:CostBits];
          b2_u[i*UB+:UB]             = b2_u[(2*i+1)*UB+:UB];
        end else begin
          b2_c[i*CostBits+:CostBits] = b2_c[2*i*CostBits+:CostBits];
          b2_u[i*UB+:UB]             = b2_u[2*i*UB+:UB];
        end
      end
    end
    b3_c = b2_c_q;
    b3_u = b2_u_q;
    for (int m = N2 / 2; m >= 1; m = m / 2) begin
      for (int i = 0; i < m; i++) begin
        if (b3_c[(2*i+1)*CostBits+:CostBits] < b3_c[2*i*CostBits+:CostBits]) begin
          b3_c[i*CostBits+:CostBits] = b3_c[(2*i+1)*CostBits+:CostBits];
          b3_u[i*UB+:UB]             = b3_u[(2*i+1)*UB+:UB];
        end else begin
          b3_c[i*CostBits+:CostBits] = b3_c[2*i*CostBits+:CostBits];
          b3_u[i*UB+:UB]             = b3_u[2*i*UB+:UB];
        end
      end
    end
  end

  always_ff @(posedge clk_i) begin
    b1_c_q    <= b1_c[N1*CostBits-1:0];
    b1_u_q    <= b1_u[N1*UB-1:0];
    b2_c_q    <= b2_c[N2*CostBits-1:0];
    b2_u_q    <= b2_u[N2*UB-1:0];
    best3_q   <= b3_c[CostBits-1:0];
    best_u3_q <= b3_u[UB-1:0];
  end

  // ---- Edge 4: the neighbours; edges 4-6: the second candidate ----------------------------------
  logic [UB:0]                  bu3;  // the best unit, one bit wider: best + 1 does not wrap
  logic [NumUnits*CostBits-1:0] s4_c;
  logic [N1*CostBits-1:0]       s5_c, s4_c_q;
  logic [N2*CostBits-1:0]       s6_c, s5_c_q;
  logic [CostBits-1:0]          minus_d;
  logic [CostBits-1:0]          plus_d;
  logic [UB-1:0]                below3, above3;  // the neighbours' units (wrapped at the ends)
  assign bu3    = {1'b0, best_u3_q};
  assign below3 = best_u3_q - 1'b1;
  assign above3 = best_u3_q + 1'b1;

  always_comb begin
    s4_c = costs_q[3];
    for (int i = 0; i < NumUnits; i++) begin
      // |i - best| <= 1: not a second candidate (compared with constants: no adder in front of
      // the tree).
      if (bu3 == (UB + 1)'(i) || bu3 == (UB + 1)'(i + 1) || (i > 0 && bu3 == (UB + 1)'(i - 1)))
        s4_c[i*CostBits+:CostBits] = None;
    end
    for (int m = NumUnits / 2; m >= N1; m = m / 2)
      for (int i = 0; i < m; i++)
        s4_c[i*CostBits+:CostBits] =
            (s4_c[(2*i+1)*CostBits+:CostBits] < s4_c[2*i*CostBits+:CostBits])
                ? s4_c[(2*i+1)*CostBits+:CostBits] : s4_c[2*i*CostBits+:CostBits];
    s5_c = s4_c_q;
    for (int m = N1 / 2; m >= N2; m = m / 2)
      for (int i = 0; i < m; i++)
        s5_c[i*CostBits+:CostBits] =
            (s5_c[(2*i+1)*CostBits+:CostBits] < s5_c[2*i*CostBits+:CostBits])
                ? s5_c[(2*i+1)*CostBits+:CostBits] : s5_c[2*i*CostBits+:CostBits];
    s6_c = s5_c_q;
    for (int m = N2 / 2; m >= 1; m = m / 2)
      for (int i = 0; i < m; i++)
        s6_c[i*CostBits+:CostBits] =
            (s6_c[(2*i+1)*CostBits+:CostBits] < s6_c[2*i*CostBits+:CostBits])
                ? s6_c[(2*i+1)*CostBits+:CostBits] : s6_c[2*i*CostBits+:CostBits];
    minus_d = best_u3_q == '0 ? None : costs_q[3][below3*CostBits+:CostBits];
    plus_d  = best_u3_q == '1 ? None : costs_q[3][above3*CostBits+:CostBits];
  end

  logic [CostBits-1:0] second6_q;
  logic [CostBits-1:0] best_q   [4:Latency];
  logic [UB-1:0]       best_u_q [4:Latency];
  logic [CostBits-1:0] minus_q  [4:Latency];
  logic [CostBits-1:0] plus_q   [4:Latency];

  always_ff @(posedge clk_i) begin
    s4_c_q      <= s4_c[N1*CostBits-1:0];
    s5_c_q      <= s5_c[N2*CostBits-1:0];
    second6_q   <= s6_c[CostBits-1:0];
    best_q[4]   <= best3_q;
    best_u_q[4] <= best_u3_q;
    minus_q[4]  <= minus_d;
    plus_q[4]   <= plus_d;
    for (int s = 5; s <= Latency; s++) begin
      best_q[s]   <= best_q[s-1];
      best_u_q[s] <= best_u_q[s-1];
      minus_q[s]  <= minus_q[s-1];
      plus_q[s]   <= plus_q[s-1];
    end
  end

  assign valid_o  = valid_q[Latency];
  assign best_o   = best_q[Latency];
  assign best_u_o = best_u_q[Latency];
  assign minus_o  = minus_q[Latency];
  assign plus_o   = plus_q[Latency];
  assign second_o = second6_q;
  assign costs_o  = costs_q[Latency];
  assign user_o   = user_q[Latency];
endmodule
