// SPDX-License-Identifier: Apache-2.0
// Map files: map_server YAML + PGM written and read back, hand-written ROS files (negate, P2),
// refused files, and the figure-11 PNG.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "stereowalk/io/image_io.hpp"
#include "stereowalk/io/io_error.hpp"
#include "stereowalk/mapping/map_files.hpp"
#include "stereowalk/mapping/occupancy_grid.hpp"

namespace {

namespace fs = std::filesystem;
namespace mapping = stereowalk::mapping;
namespace io = stereowalk::io;
using stereowalk::Plane;

class MapFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("stereowalk_mapping_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& bytes) {
    fs::create_directories((dir_ / name).parent_path());
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }
  std::string read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // The message of the IoError reading `yaml` throws ("" if none).
  std::string read_error(const fs::path& yaml) {
    try {
      mapping::read_map_server(yaml);
    } catch (const io::IoError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

float trinary(float v) {
  if (v < 0.0f) return mapping::kUnknown;
  if (v >= 0.65f) return 1.0f;
  if (v <= 0.196f) return 0.0f;
  return mapping::kUnknown;
}

const std::string kYaml =
    "image: map.pgm\nresolution: 0.05\norigin: [-1.0, 2.5, 0.0]\nnegate: 0\n"
    "occupied_thresh: 0.65\nfree_thresh: 0.196\n";

TEST_F(MapFiles, MapServerRoundTrip) {
  mapping::GridMap map(7, 5, 0.04);
  map.origin = {-2.02, 0.1 + 1e-9};
  const float values[] = {mapping::kUnknown, 0.0f, 0.1f, 0.196f, 0.3f, 0.5f, 0.65f, 0.97f, 1.0f};
  for (std::size_t i = 0; i < map.occupancy.size(); ++i) map.occupancy[i] = values[(i * 5) % 9];
  mapping::write_map_server(dir_ / "grid.yaml", map);

  ASSERT_TRUE(fs::exists(dir_ / "grid.pgm"));
  for (const auto& e : fs::directory_iterator(dir_))  // nothing but the two files
    EXPECT_TRUE(e.path().filename() == "grid.yaml" || e.path().filename() == "grid.pgm")
        << e.path();
  const std::string yaml = read(dir_ / "grid.yaml");
  EXPECT_NE(yaml.find("image: grid.pgm\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("negate: 0\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("occupied_thresh: 0.65\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("free_thresh: 0.196\n"), std::string::npos) << yaml;
  const std::string pgm = read(dir_ / "grid.pgm");
  ASSERT_EQ(pgm.substr(0, 2), "P5");
  // map_saver's values; the last row of the file is the map's row 0.
  const std::string pixels = pgm.substr(pgm.size() - 35);
  EXPECT_EQ(static_cast<unsigned char>(pixels[28 + 0]), 205);  // (0, 0): unknown
  EXPECT_EQ(static_cast<unsigned char>(pixels[28 + 1]), 205);  // (1, 0): 0.5
  EXPECT_EQ(static_cast<unsigned char>(pixels[28 + 2]), 254);  // (2, 0): 0
  EXPECT_EQ(static_cast<unsigned char>(pixels[28 + 3]), 0);    // (3, 0): 0.65

  const mapping::GridMap back = mapping::read_map_server(dir_ / "grid.yaml");
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.resolution, 0.04);
  EXPECT_EQ(back.origin, map.origin);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) EXPECT_EQ(back.at(x, y), trinary(map.at(x, y))) << x << ", " << y;
  // Writing it again gives the same files.
  mapping::write_map_server(dir_ / "again.yaml", back);
  EXPECT_EQ(read(dir_ / "again.pgm"), pgm);
}

TEST_F(MapFiles, SnapshotOfTheOccupancyGridRoundTrips) {
  mapping::OccupancyGrid grid;
  std::vector<stereowalk::perception::FloorPoint> points;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector2d c = grid.cell_centre(60 + k, 40);
    points.push_back({Eigen::Vector3f(static_cast<float>(c.x()), static_cast<float>(c.y()), 0.1f),
                      k < 3 ? stereowalk::perception::PointClass::kObstacle
                            : stereowalk::perception::PointClass::kFloor});
    points.push_back(points.back());
  }
  for (std::uint32_t f = 1; f <= 5; ++f) grid.update(points, Eigen::Isometry2d::Identity(), f);
  const mapping::GridMap map = grid.snapshot();
  mapping::write_map_server(dir_ / "snap.yaml", map);
  const mapping::GridMap back = mapping::read_map_server(dir_ / "snap.yaml");
  EXPECT_EQ(back.origin, map.origin);
  EXPECT_EQ(back.at(60, 40), 1.0f);
  EXPECT_EQ(back.at(64, 40), 0.0f);
  EXPECT_TRUE(back.unknown(50, 50));
}

TEST_F(MapFiles, ReadsHandWrittenRosFilesWithNegateAndAsciiPgm) {
  // 3 x 2, 8-bit ASCII with comments; negate 1: p = v / 255.
  write("images/floor.pgm", "P2\n# a comment\n3 2\n# another\n255\n0 255 128\n  10\n200 60\n");
  const fs::path yaml = write("floor.yaml",
                              "# hand written\nimage: \"images/floor.pgm\"   # relative\n"
                              "resolution: 0.1\norigin: [ 1.5, -0.25, 0 ]\nnegate: 1\n"
                              "occupied_thresh: 0.7\nfree_thresh: 0.2\nmode: trinary\n");
  const mapping::GridMap map = mapping::read_map_server(yaml);
  ASSERT_EQ(map.width, 3);
  ASSERT_EQ(map.height, 2);
  EXPECT_EQ(map.resolution, 0.1);
  EXPECT_EQ(map.origin, Eigen::Vector2d(1.5, -0.25));
  // Top row of the image (0 255 128) is y = 1.
  EXPECT_EQ(map.at(0, 1), 0.0f);            // p 0: free
  EXPECT_EQ(map.at(1, 1), 1.0f);            // p 1: occupied
  EXPECT_EQ(map.at(2, 1), mapping::kUnknown);  // p 0.5
  EXPECT_EQ(map.at(0, 0), 0.0f);            // p 0.04
  EXPECT_EQ(map.at(1, 0), 1.0f);            // p 0.78
  EXPECT_EQ(map.at(2, 0), mapping::kUnknown);  // p 0.235

  // 16-bit binary, negate absent (0), scale mode: in between keeps a probability.
  std::string pgm16 = "P5 2 1 65535\n";
  pgm16 += std::string("\x00\x00\x80\x00", 4);
  write("deep.pgm", pgm16);
  const mapping::GridMap scaled = mapping::read_map_server(
      write("deep.yaml", "image: deep.pgm\nresolution: 1\norigin: [0, 0, 0]\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: scale\n"));
  EXPECT_EQ(scaled.at(0, 0), 1.0f);  // 0: black, occupied
  EXPECT_GT(scaled.at(1, 0), 0.3f);  // mid-gray: p 0.5 scaled into 0.01 .. 0.99
  EXPECT_LT(scaled.at(1, 0), 0.7f);
}

TEST_F(MapFiles, RefusesBadFilesNamingThem) {
  write("map.pgm", "P5\n2 2\n255\n" + std::string(4, '\xfe'));
  const auto yaml_without = [&](const std::string& key) {
    std::istringstream lines(kYaml);
    std::string line, out;
    while (std::getline(lines, line))
      if (line.rfind(key + ":", 0) != 0) out += line + "\n";
    return out;
  };
  EXPECT_TRUE(read_error(write("good.yaml", kYaml)).empty());
  for (const std::string key : {"image", "resolution", "origin", "occupied_thresh", "free_thresh"}) {
    const fs::path yaml = write("no_" + key + ".yaml", yaml_without(key));
    const std::string e = read_error(yaml);
    EXPECT_NE(e.find(yaml.string()), std::string::npos) << e;
    EXPECT_NE(e.find("missing key '" + key + "'"), std::string::npos) << e;
  }
  const auto refused = [&](const std::string& name, const std::string& yaml,
                           const std::string& problem, const std::string& file = "") {
    const fs::path path = write(name, yaml);
    const std::string e = read_error(path);
    EXPECT_NE(e.find(file.empty() ? path.string() : (dir_ / file).string()), std::string::npos)
        << name << ": " << e;
    EXPECT_NE(e.find(problem), std::string::npos) << name << ": " << e;
  };
  refused("bad_number.yaml", yaml_without("resolution") + "resolution: 0.05m\n", "not a number");
  refused("negative.yaml", yaml_without("resolution") + "resolution: -1\n", "positive");
  refused("origin.yaml", yaml_without("origin") + "origin: [1, 2]\n", "three numbers");
  refused("yaw.yaml", yaml_without("origin") + "origin: [1, 2, 0.5]\n", "rotated");
  refused("negate.yaml", kYaml + "negate2: 1\nnegate: maybe\n", "duplicate key 'negate'");
  refused("mode.yaml", kYaml + "mode: fancy\n", "trinary, scale or raw");
  refused("junk.yaml", kYaml + "just words\n", "expected 'key: value'");
  refused("no_image.yaml", yaml_without("image") + "image: gone.pgm\n", "missing", "gone.pgm");
  write("short.pgm", "P5\n3 3\n255\n" + std::string(8, '\0'));
  refused("short.yaml", yaml_without("image") + "image: short.pgm\n", "truncated PGM: 8 of 9",
          "short.pgm");
  write("short2.pgm", "P2\n2 2\n255\n1 2 3\n");
  refused("short2.yaml", yaml_without("image") + "image: short2.pgm\n", "truncated PGM: 3 of 4",
          "short2.pgm");
  write("header.pgm", "P5\n2 x\n255\n");
  refused("header.yaml", yaml_without("image") + "image: header.pgm\n", "height is not a number",
          "header.pgm");
  write("above.pgm", "P2 1 1 100 101\n");
  refused("above.yaml", yaml_without("image") + "image: above.pgm\n", "bad PGM sample",
          "above.pgm");
  EXPECT_NE(read_error(dir_ / "absent.yaml").find("absent.yaml: map YAML missing"),
            std::string::npos);
}

// A header claiming more pixels than the file holds is refused before anything is allocated,
// and '#' inside a file name is no comment.
TEST_F(MapFiles, AHugeClaimIsRefusedAndHashesInNamesWork) {
  write("huge.pgm", "P5 65535 65535 255\n\x01\x02");
  const fs::path yaml = write("huge.yaml", "image: huge.pgm\nresolution: 0.05\n"
                                           "origin: [0.0, 0.0, 0.0]\noccupied_thresh: 0.65\n"
                                           "free_thresh: 0.196\n");
  EXPECT_NE(read_error(yaml).find("truncated"), std::string::npos) << read_error(yaml);
  mapping::GridMap map(3, 2, 0.05, 0.0f);
  map.at(1, 1) = 1.0f;
  mapping::write_map_server(dir_ / "a#b.yaml", map);
  const mapping::GridMap back = mapping::read_map_server(dir_ / "a#b.yaml");
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.at(1, 1), 1.0f);
}

TEST_F(MapFiles, WriteFailsNamingTheFileAndLeavesNothing) {
  write("blocker", "a file where the directory should be");
  const mapping::GridMap map(3, 3, 0.05, 0.0f);
  try {
    mapping::write_map_server(dir_ / "blocker" / "map.yaml", map);
    FAIL() << "no IoError";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("blocker"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mapping::write_map_server(dir_ / "x.yaml", mapping::GridMap(3, 3, 0.0)),
               std::invalid_argument);
  mapping::GridMap wrong(3, 3, 0.05);
  wrong.occupancy.pop_back();
  EXPECT_THROW(mapping::write_map_server(dir_ / "x.yaml", wrong), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir_ / "x.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "x.pgm"));
}

TEST_F(MapFiles, GridPngShowsCellsRobotAndPath) {
  // 20 x 12 cells of 0.05 m: free everywhere, an unknown block at the left, an obstacle column.
  mapping::GridMap map(20, 12, 0.05, 0.0f);
  map.origin = {-0.5, -0.3};
  for (int y = 0; y < 12; ++y) {
    map.at(0, y) = mapping::kUnknown;
    map.at(1, y) = mapping::kUnknown;
    map.at(15, y) = 1.0f;
  }
  map.at(16, 0) = 0.75f;
  mapping::GridPngOptions options;
  options.robot = mapping::RobotPose2d{{0.0, 0.0}, 0.0};
  options.path = {{0.0, 0.0}, {0.0, 0.2}, {0.3, 0.2}};
  const Plane<io::Rgb> image = mapping::render_grid(map, options);
  ASSERT_EQ(image.width(), 80);
  ASSERT_EQ(image.height(), 48);
  // Pixel of a map point: x right, the map's y up.
  const auto pixel = [&](double x, double y) {
    const Eigen::Vector2d c = (Eigen::Vector2d(x, y) - map.origin) / map.resolution * 4.0;
    return image.at(static_cast<int>(c.x()), 47 - static_cast<int>(c.y()));
  };
  const io::Rgb white{255, 255, 255};
  EXPECT_EQ(pixel(0.4, -0.25), white);                             // a free cell
  EXPECT_EQ(pixel(-0.47, 0.0), options.unknown_colour);            // unknown: blue
  EXPECT_EQ(pixel(0.27, -0.15), (io::Rgb{0, 0, 0}));               // obstacle column x 15
  EXPECT_EQ(image.at(16 * 4 + 1, 47 - 1), (io::Rgb{64, 64, 64}));  // 0.75: dark gray, bottom row
  EXPECT_EQ(pixel(0.01, 0.01), options.robot_colour);              // the robot's icon
  EXPECT_EQ(pixel(0.12, 0.0), options.robot_colour);               // its nose points along +x
  EXPECT_EQ(pixel(-0.16, 0.0), white);                             // its back is short
  EXPECT_EQ(pixel(0.0, 0.15), options.path_colour);                // the path's first leg
  EXPECT_EQ(pixel(0.2, 0.2), options.path_colour);                 // its second
  EXPECT_EQ(pixel(0.0, -0.15), white);
  // Arrow heads are wider than the line: somewhere along the path beside the line is green.
  int arrow_pixels = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const double mx = map.origin.x() + (x + 0.5) / 80.0 * 1.0;
      const double my = map.origin.y() + (47 - y + 0.5) / 48.0 * 0.6;
      const bool near_line = (std::abs(mx) < 0.03 && my > 0.0 && my < 0.23) ||
                             (std::abs(my - 0.2) < 0.03 && mx > -0.03 && mx < 0.33);
      if (image.at(x, y) == options.path_colour && !near_line) ++arrow_pixels;
    }
  EXPECT_GT(arrow_pixels, 0);

  mapping::write_grid_png(dir_ / "grid.png", map, options);
  const Plane<std::uint8_t> luma = io::read_luma(dir_ / "grid.png");
  EXPECT_EQ(luma.width(), 80);
  EXPECT_EQ(luma.height(), 48);
  EXPECT_EQ(luma.at(79, 0), 255);
  mapping::GridPngOptions no_pixels;
  no_pixels.pixels_per_cell = 0;
  EXPECT_THROW(mapping::render_grid(map, no_pixels), std::invalid_argument);
}

}  // namespace
