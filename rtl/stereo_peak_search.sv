// Peak search over the disparity units' scores (hls_cpp/README.md stage 4): local maxima, the
// best and second-best of them, and the best's neighbour scores, for NumUnits scores per
// element and Passes = 64 / NumUnits elements per pixel (pass p holds d = p*NumUnits + u).
//
// Leaf l of pass p stands for d = p*NumUnits + l - 1: its right neighbour is unit l of this pass,
// and leaf 0 is the previous pass's last unit (carried over), so that every local-maximum test
// sees both neighbours. The pixel's last disparity (unit NumUnits-1 of the last pass) has no
// right neighbour and is merged in after the tree. Scores of disparities outside the searched
// range arrive as STEREO_NO_PEAK, which is never a local maximum and counts as minus infinity
// for its neighbours. A top-2 merge tree (registered every two levels) reduces each pass, and an
// accumulator merges the passes.
//
// valid_i, first_pass_i, last_pass_i, pass_i, scores_i and side_i enter together; one pixel's
// passes arrive in order, back to back or with bubbles. valid_o (only for the last pass) comes
// Latency = ceil(log2(NumUnits) / 2) + 1 clocks later with that pixel's result and its side_o.
module stereo_peak_search (
  clk_i,
  rst_ni,
  flush_i,
  valid_i,
  first_pass_i,
  last_pass_i,
  pass_i,
  scores_i,
  side_i,
  valid_o,
  best_o,
  best_minus_o,
  best_plus_o,
  second_o,
  best_d_o,
  side_o
);
`include "stereo_fixed_point.vh"
  parameter integer NumUnits = 64;
  parameter integer SideBits = 1;
  localparam integer SB = STEREO_SCORE_BITS;
  localparam integer DB = STEREO_DISP_BITS;
  localparam integer CB = 4 * SB + DB;  // candidate: {score, second, minus, plus, d}
  localparam integer Passes = STEREO_MAX_DISPARITIES / NumUnits;
  localparam integer PassBits = (Passes > 1) ? $clog2(Passes) : 1;
  localparam integer Levels = $clog2(NumUnits);
  localparam integer TreeStages = (Levels + 1) / 2;
  // Metadata that travels beside the tree: valid, first, last, the final leaf, side data.
  localparam integer MetaBits = 2 + CB + SideBits;

  input  logic                   clk_i;
  input  logic                   rst_ni;
  input  logic                   flush_i;
  input  logic                   valid_i;
  input  logic                   first_pass_i;
  input  logic                   last_pass_i;
  input  logic [PassBits-1:0]    pass_i;
  input  logic [NumUnits*SB-1:0] scores_i;
  input  logic [SideBits-1:0]    side_i;
  output logic                   valid_o;
  output logic [SB-1:0]          best_o;
  output logic [SB-1:0]          best_minus_o;
  output logic [SB-1:0]          best_plus_o;
  output logic [SB-1:0]          second_o;
  output logic [DB-1:0]          best_d_o;
  output logic [SideBits-1:0]    side_o;

  // ---- Leaves -----------------------------------------------------------------------------------
  logic signed [SB-1:0] carry_last_q;    // previous pass: score of its last unit
  logic signed [SB-1:0] carry_before_q;  // ... and of the unit before it
  logic signed [SB-1:0] carry_last;
  logic signed [SB-1:0] carry_before;
  logic [NumUnits*CB-1:0] leaves;
  logic [CB-1:0]          final_leaf;

  function automatic logic signed [SB-1:0] score_at(input logic [NumUnits*SB-1:0] s,
                                                    input integer u);
    score_at = s[u*SB+:SB];
  endfunction

  function automatic logic [CB-1:0] leaf(input logic signed [SB-1:0] v,
                                         input logic signed [SB-1:0] prev,
                                         input logic signed [SB-1:0] next,
                                         input logic [DB-1:0] d);
    logic local_max;
    local_max = (v > prev) && (v >= next);
    leaf = {local_max ? v : STEREO_NO_PEAK, STEREO_NO_PEAK, prev, next, d};
  endfunction

  // Top-2 merge of two candidates: the winner has the higher score, the smaller d on ties;
  // second = max(winner's second, loser's score). The order of merging never changes the
  // result, so the tree gives exactly the model's sequential scan.
  function automatic logic [CB-1:0] merge(input logic [CB-1:0] a, input logic [CB-1:0] b);
    logic signed [SB-1:0] a_score;
    logic signed [SB-1:0] a_second;
    logic signed [SB-1:0] b_score;
    logic signed [SB-1:0] b_second;
    logic                 a_wins;
    logic signed [SB-1:0] second;
    a_score  = a[CB-1-:SB];
    a_second = a[CB-1-SB-:SB];
    b_score  = b[CB-1-:SB];
    b_second = b[CB-1-SB-:SB];
    a_wins   = (a_score > b_score) || (a_score == b_score && a[DB-1:0] <= b[DB-1:0]);
    if (a_wins) second = (a_second > b_score) ? a_second : b_score;
    else second = (b_second > a_score) ? b_second : a_score;
    merge = a_wins ? {a_score, second, a[2*SB+DB-1:0]} : {b_score, second, b[2*SB+DB-1:0]};
  endfunction

  always_comb begin : leaves_comb
    logic signed [SB-1:0] v;
    logic signed [SB-1:0] prev;
    logic [DB-1:0]        d;
    carry_last   = first_pass_i ? STEREO_NO_PEAK : carry_last_q;
    carry_before = first_pass_i ? STEREO_NO_PEAK : carry_before_q;
    for (int l = 0; l < NumUnits; l++) begin
      // (Indices clamped at 0: Yosys elaborates the branch that is not taken too.)
      v = (l == 0) ? carry_last : score_at(scores_i, (l > 0) ? l - 1 : 0);
      if (l == 0) prev = carry_before;
      else if (l == 1) prev = carry_last;
      else prev = score_at(scores_i, (l > 1) ? l - 2 : 0);
      d = DB'({{(32 - PassBits){1'b0}}, pass_i} * NumUnits + l - 1);
      leaves[l*CB+:CB] = leaf(v, prev, score_at(scores_i, l), d);
    end
    final_leaf = leaf(last_pass_i ? score_at(scores_i, NumUnits - 1) : STEREO_NO_PEAK,
                      (NumUnits > 1) ? score_at(scores_i, NumUnits - 2) : carry_last,
                      STEREO_NO_PEAK, DB'(STEREO_MAX_DISPARITIES - 1));
  end

  always_ff @(posedge clk_i) begin
    if (valid_i) begin
      carry_last_q   <= score_at(scores_i, NumUnits - 1);
      carry_before_q <= (NumUnits > 1) ? score_at(scores_i, NumUnits - 2) : carry_last;
    end
  end

  // ---- Merge tree ---------------------------------------------------------------------------
  // Stage g merges two levels: NumUnits >> 2g candidates in, NumUnits >> (2g + 2) out (the last
  // stage one level when Levels is odd). Stage g's output register holds LevelBits at
  // [g * LevelBits +: LevelBits] of tree_q (flat: Yosys 0.23 has no multi-dimensional packed
  // arrays); stage 0's input is the leaves.
  localparam integer LevelBits = NumUnits * CB;
  logic [TreeStages*LevelBits-1:0] tree_d;
  logic [TreeStages*LevelBits-1:0] tree_q;

  always_comb begin : tree_comb
    logic [LevelBits-1:0] level;
    for (int g = 0; g < TreeStages; g++) begin
      level = (g == 0) ? leaves : tree_q[(g-1)*LevelBits+:LevelBits];
      for (int k = 2 * g + 1; k <= 2 * g + 2 && k <= Levels; k++) begin
        for (int i = 0; i < (NumUnits >> k); i++) begin
          level[i*CB+:CB] = merge(level[2*i*CB+:CB], level[(2*i+1)*CB+:CB]);
        end
      end
      tree_d[g*LevelBits+:LevelBits] = level;
    end
  end

  always_ff @(posedge clk_i) tree_q <= tree_d;

  // ---- Metadata beside the tree ---------------------------------------------------------------
  logic [MetaBits-1:0] meta_q [TreeStages];
  logic [TreeStages-1:0] meta_valid_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      meta_valid_q <= '0;
    end else begin
      meta_valid_q[0] <= valid_i && !flush_i;
      for (int s = 1; s < TreeStages; s++) meta_valid_q[s] <= meta_valid_q[s-1] && !flush_i;
    end
  end

  always_ff @(posedge clk_i) begin
    meta_q[0] <= {first_pass_i, last_pass_i, final_leaf, side_i};
    for (int s = 1; s < TreeStages; s++) meta_q[s] <= meta_q[s-1];
  end

  logic                tree_valid;
  logic                tree_first;
  logic                tree_last;
  logic [CB-1:0]       tree_final_leaf;
  logic [SideBits-1:0] tree_side;
  logic [CB-1:0]       tree_best;
  assign tree_valid = meta_valid_q[TreeStages-1];
  assign {tree_first, tree_last, tree_final_leaf, tree_side} = meta_q[TreeStages-1];
  assign tree_best = tree_q[(TreeStages-1)*LevelBits+:CB];

  // ---- Passes: accumulate, then the last disparity ------------------------------------------
  logic [CB-1:0] acc_q;
  logic [CB-1:0] acc_merged;
  logic [CB-1:0] pixel_d;
  logic [CB-1:0] with_acc;

  assign acc_merged = merge(acc_q, tree_best);
  assign with_acc = tree_first ? tree_best : acc_merged;
  assign pixel_d = merge(with_acc, tree_final_leaf);

  always_ff @(posedge clk_i) begin
    if (tree_valid) acc_q <= with_acc;
  end

  logic                valid_out_q;
  logic [CB-1:0]       pixel_q;
  logic [SideBits-1:0] side_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid_out_q <= 1'b0;
    else valid_out_q <= tree_valid && tree_last && !flush_i;
  end

  always_ff @(posedge clk_i) begin
    pixel_q <= pixel_d;
    side_q  <= tree_side;
  end

  assign valid_o = valid_out_q;
  assign {best_o, second_o, best_minus_o, best_plus_o, best_d_o} = pixel_q;
  assign side_o = side_q;
endmodule
