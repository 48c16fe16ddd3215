// The reciprocal square root table hls::kRsqrtLut: entry i is floor(2^21 / sqrt(vn)) for
// vn = STEREO_RSQRT_INDEX_MIN + i, saturated, loaded by $readmemh from the generated
// stereo_rsqrt_lut.memh (LutFile: its path).
//
// Synchronous read, one clock, like a block RAM with its output register: data_o is the entry
// at the address presented before the previous rising edge. No reset (ROM output register).
// Non-ANSI header: the port widths come from the generated include, which must sit inside
// the module (Yosys 0.23 has no package import in module headers).
module stereo_rsqrt_rom (
  clk_i,
  addr_i,
  data_o
);
`include "stereo_fixed_point.vh"
  parameter LutFile = "stereo_rsqrt_lut.memh";
  localparam integer AddrBits = $clog2(STEREO_RSQRT_LUT_DEPTH);

  input  logic                              clk_i;
  input  logic [AddrBits-1:0]               addr_i;
  output logic [STEREO_RSQRT_LUT_WIDTH-1:0] data_o;

  logic [STEREO_RSQRT_LUT_WIDTH-1:0] rom [STEREO_RSQRT_LUT_DEPTH];
  logic [STEREO_RSQRT_LUT_WIDTH-1:0] data_q;

  initial begin
    $readmemh(LutFile, rom);
  end

  always_ff @(posedge clk_i) begin
    data_q <= rom[addr_i];
  end

  assign data_o = data_q;
endmodule
