// SPDX-License-Identifier: Apache-2.0
// Reset synchronizer: asynchronous assert, synchronous release. rst_no falls as soon as rst_ni
// falls (no clock needed) and rises on the second rising edge of clk_i after rst_ni rose, so
// that every flop leaves reset in the same cycle, never close to a clock edge.
module stereo_reset_sync (
  input  logic clk_i,
  input  logic rst_ni,
  output logic rst_no
);
  logic [1:0] sync_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) sync_q <= 2'b00;
    else sync_q <= {sync_q[0], 1'b1};
  end

  assign rst_no = sync_q[1];
endmodule
