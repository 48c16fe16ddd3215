// SPDX-License-Identifier: Apache-2.0
// geometry::StereoCamera: camera.yaml as the renderer writes it, refused files, and points from
// disparity against the renderer's ground truth (its depth map and its world points).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/io/io_error.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace {

namespace fs = std::filesystem;
namespace geometry = stereowalk::geometry;
namespace scene = stereowalk::scene;

class StereoCameraFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("stereowalk_geometry_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(StereoCameraFile, TheRenderersFileReadsBack) {
  const scene::CameraRig rig = scene::make_head_rig(0.52, 0.4);
  scene::write_camera_yaml(dir_ / "camera.yaml", rig, 0.52, 0.4);
  const geometry::StereoCamera c = geometry::read_camera_yaml(dir_ / "camera.yaml");
  EXPECT_EQ(c.image_width, rig.width);
  EXPECT_EQ(c.image_height, rig.height);
  EXPECT_DOUBLE_EQ(c.fx, rig.fx);
  EXPECT_DOUBLE_EQ(c.fy, rig.fy);
  EXPECT_DOUBLE_EQ(c.cx, rig.cx);
  EXPECT_DOUBLE_EQ(c.cy, rig.cy);
  EXPECT_DOUBLE_EQ(c.baseline, rig.baseline);
  ASSERT_TRUE(c.camera_height && c.camera_pitch);
  EXPECT_DOUBLE_EQ(*c.camera_height, 0.52);
  EXPECT_DOUBLE_EQ(*c.camera_pitch, 0.4);
}

TEST_F(StereoCameraFile, PriorsAreOptional) {
  geometry::StereoCamera c;
  c.fx = 410.5;
  c.cx = 170.25;
  geometry::write_camera_yaml(dir_ / "c.yaml", c);
  const geometry::StereoCamera back = geometry::read_camera_yaml(dir_ / "c.yaml");
  EXPECT_DOUBLE_EQ(back.fx, 410.5);
  EXPECT_DOUBLE_EQ(back.cx, 170.25);
  EXPECT_FALSE(back.camera_height);
  EXPECT_FALSE(back.camera_pitch);
}

TEST_F(StereoCameraFile, BadFilesAreRefusedNamingTheProblem) {
  const std::string good = "%YAML:1.0\n---\nimage_width: 352\nimage_height: 288\nfx: 200.\n"
                           "fy: 200.\ncx: 175.5\ncy: 143.5\nbaseline: 0.05\n";
  EXPECT_NO_THROW(geometry::read_camera_yaml(write("good.yaml", good)));
  auto expect_refused = [&](const std::string& name, const std::string& text,
                            const std::string& message) {
    try {
      geometry::read_camera_yaml(write(name, text));
      ADD_FAILURE() << name << " was accepted";
    } catch (const stereowalk::io::IoError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  auto without = [&](const std::string& key) {
    std::string t = good;
    t.erase(t.find(key + ":"), t.find('\n', t.find(key + ":")) - t.find(key + ":") + 1);
    return t;
  };
  expect_refused("nofx.yaml", without("fx"), "missing key 'fx'");
  expect_refused("nobase.yaml", without("baseline"), "missing key 'baseline'");
  expect_refused("text.yaml", good + "camera_height: high\n", "'camera_height' is not a number");
  expect_refused("zero.yaml", good.substr(0, good.find("baseline")) + "baseline: 0.\n",
                 "baseline must be positive");
  expect_refused("width.yaml", "%YAML:1.0\n---\nimage_width: 35.5\n", "not a whole number");
  expect_refused("pp.yaml", good.substr(0, good.find("cx:")) + "cx: 400.\ncy: 143.5\nbaseline: 0.05\n",
                 "principal point");
  expect_refused("pitch.yaml", good + "camera_pitch: 2.\n", "camera_pitch must be within");
  expect_refused("garbage.yaml", "\x01\x02 not yaml [", "");
  try {
    geometry::read_camera_yaml(dir_ / "missing.yaml");
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const stereowalk::io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.yaml"), std::string::npos);
  }
}

// A calibrated camera as `calibrate` writes it: rectified geometry = P1's, baseline from P2.
geometry::StereoCamera calibrated_camera() {
  geometry::StereoCamera c;
  geometry::StereoCalibration cal;
  cal.left = {201.25, 200.5, 177.125, 141.75, {-0.031, 0.0052, 2.1e-4, -3.3e-4, 1e-5}};
  cal.right = {199.5, 198.875, 173.0625, 145.5, {-0.029, 0.0049, -1.2e-4, 2.7e-4, 0.0}};
  cal.rotation = Eigen::AngleAxisd(0.006, Eigen::Vector3d(0.3, -0.5, 0.8).normalized());
  cal.translation = Eigen::Vector3d(-0.05, 0.0007, -0.0002);
  cal.rect_left = Eigen::AngleAxisd(0.004, Eigen::Vector3d(0.1, 0.7, -0.2).normalized());
  cal.rect_right = Eigen::AngleAxisd(0.005, Eigen::Vector3d(-0.4, 0.2, 0.6).normalized());
  const double f = 196.3125, b = 0.0500049;
  cal.proj_left << f, 0, 171.5, 0, 0, f, 142.25, 0, 0, 0, 1, 0;
  cal.proj_right = cal.proj_left;
  cal.proj_right(0, 3) = -f * b;
  cal.reprojection_error_px = 0.123;
  c.fx = c.fy = f;
  c.cx = 171.5;
  c.cy = 142.25;
  c.baseline = -cal.proj_right(0, 3) / cal.proj_right(0, 0);
  c.camera_height = 0.45;
  c.calibration = cal;
  return c;
}

TEST_F(StereoCameraFile, CalibrationRoundTrips) {
  const geometry::StereoCamera c = calibrated_camera();
  ASSERT_FALSE(c.check()) << *c.check();
  geometry::write_camera_yaml(dir_ / "cal.yaml", c);
  const geometry::StereoCamera back = geometry::read_camera_yaml(dir_ / "cal.yaml");
  ASSERT_TRUE(back.calibration);
  const geometry::StereoCalibration& a = *c.calibration;
  const geometry::StereoCalibration& b = *back.calibration;
  // Written with 17 significant digits: every number comes back exactly.
  EXPECT_EQ(back.fx, c.fx);
  EXPECT_EQ(back.baseline, c.baseline);
  for (const auto& [x, y] : {std::pair{a.left, b.left}, std::pair{a.right, b.right}}) {
    EXPECT_EQ(x.fx, y.fx);
    EXPECT_EQ(x.fy, y.fy);
    EXPECT_EQ(x.cx, y.cx);
    EXPECT_EQ(x.cy, y.cy);
    EXPECT_EQ(x.distortion, y.distortion);
  }
  EXPECT_EQ(a.rotation, b.rotation);
  EXPECT_EQ(a.translation, b.translation);
  EXPECT_EQ(a.rect_left, b.rect_left);
  EXPECT_EQ(a.rect_right, b.rect_right);
  EXPECT_EQ(a.proj_left, b.proj_left);
  EXPECT_EQ(a.proj_right, b.proj_right);
  EXPECT_EQ(a.reprojection_error_px, b.reprojection_error_px);
  // A file without the calibration still reads as a rectified camera.
  geometry::StereoCamera plain = c;
  plain.calibration.reset();
  geometry::write_camera_yaml(dir_ / "plain.yaml", plain);
  EXPECT_FALSE(geometry::read_camera_yaml(dir_ / "plain.yaml").calibration);
}

TEST_F(StereoCameraFile, InconsistentCalibrationsAreRefusedNamingTheKey) {
  auto refused = [](const geometry::StereoCamera& c, const std::string& message) {
    const auto problem = c.check();
    ASSERT_TRUE(problem) << "accepted, expected: " << message;
    EXPECT_NE(problem->find(message), std::string::npos) << *problem;
  };
  geometry::StereoCamera c = calibrated_camera();
  c.fx += 0.5;
  refused(c, "rect_left_projection");
  c = calibrated_camera();
  c.baseline *= 1.01;
  refused(c, "rect_right_projection");
  c = calibrated_camera();
  c.calibration->right.distortion[1] = std::numeric_limits<double>::quiet_NaN();
  refused(c, "right_distortion");
  c = calibrated_camera();
  c.calibration->rotation(0, 1) += 0.1;
  refused(c, "stereo_rotation");
  c = calibrated_camera();
  c.calibration->left.fx = 0;
  refused(c, "left_camera_matrix");
  c = calibrated_camera();
  c.calibration->reprojection_error_px = std::numeric_limits<double>::infinity();
  refused(c, "reprojection_error");
  EXPECT_THROW(geometry::write_camera_yaml(dir_ / "bad.yaml", c), std::invalid_argument);

  // In a file: a missing part of the calibration, a matrix of the wrong shape.
  geometry::write_camera_yaml(dir_ / "cal.yaml", calibrated_camera());
  std::string text;
  {
    std::ifstream in(dir_ / "cal.yaml");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto expect_refused = [&](const std::string& name, const std::string& t,
                            const std::string& message) {
    try {
      geometry::read_camera_yaml(write(name, t));
      ADD_FAILURE() << name << " was accepted";
    } catch (const stereowalk::io::IoError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  const auto at = text.find("stereo_translation:");
  ASSERT_NE(at, std::string::npos);
  const auto next = text.find("rect_left_rotation:");
  expect_refused("notrans.yaml", text.substr(0, at) + text.substr(next),
                 "missing key 'stereo_translation'");
  const auto err = text.find("reprojection_error:");
  expect_refused("noerr.yaml", text.substr(0, err), "missing key 'reprojection_error'");
  // The translation as a 2x1 matrix.
  std::string shape = text;
  shape.replace(shape.find("rows: 3", at), 7, "rows: 2");
  const auto data = shape.find("data: [", at) + 7;
  shape.erase(data, shape.find(',', data) + 1 - data);
  expect_refused("shape.yaml", shape, "'stereo_translation' is not a 3x1 matrix");
}

// Ground truth in, ground truth out: the renderer's true disparity, quantized to the engine's
// 1/16 px, back-projected, lands on the renderer's depth (within the quantization) and on the
// world points the renderer computes.
TEST(DisparityToPoints, MatchesTheRenderersGroundTruth) {
  const scene::CameraRig rig = scene::make_head_rig();
  const scene::RenderedPair pair = scene::render(scene::make_scene("default"), rig, {}, 1, 2);
  const geometry::StereoCamera camera = scene::stereo_camera(rig, 0.45, 0.5);
  stereowalk::hls::DisparityFrame f{stereowalk::Plane<std::uint16_t>(rig.width, rig.height),
                                    stereowalk::Plane<std::uint8_t>(rig.width, rig.height),
                                    stereowalk::Plane<std::uint8_t>(rig.width, rig.height)};
  long expected = 0;
  for (int v = 0; v < rig.height; ++v)
    for (int u = 0; u < rig.width; ++u) {
      const float d = pair.gt_disparity.at(u, v);
      if (!std::isfinite(d) || d < 1.0f || d > 63.0f) continue;
      f.disparity16.at(u, v) = static_cast<std::uint16_t>(std::lround(d * 16.0));
      f.reliability.at(u, v) = static_cast<std::uint8_t>((u + v) % 200 + 1);
      f.flags.at(u, v) = stereowalk::hls::kFlagValid;
      ++expected;
    }
  ASSERT_GT(expected, rig.width * rig.height / 2);
  const auto points = geometry::disparity_to_points(f, camera);
  ASSERT_EQ(static_cast<long>(points.size()), expected);
  double worst = 0;  // the largest world-position error, in units of its rounding bound
  for (const auto& p : points) {
    const double z = pair.gt_depth.at(p.u, p.v);
    const double d = pair.gt_disparity.at(p.u, p.v);
    // 1/32 px of rounding in disparity is dz = z * (1/32) / d.
    EXPECT_NEAR(p.position.z(), z, z / (32.0 * d) + 1e-4) << p.u << "," << p.v;
    const Eigen::Vector3d world = scene::world_point(rig, p.u, p.v, z);
    const Eigen::Vector3d mine = rig.world_from_left * p.position.cast<double>();
    // The same rounding moves the point along its ray by |ray| / (32 d).
    const double bound = p.position.cast<double>().norm() / (32.0 * d) + 1e-4;
    worst = std::max(worst, (world - mine).norm() / bound);
    EXPECT_EQ(p.reliability, f.reliability.at(p.u, p.v));
  }
  EXPECT_LE(worst, 1.0);  // disparity quantization only
  // Reliability threshold and invalid pixels.
  const auto reliable = geometry::disparity_to_points(f, camera, 150);
  EXPECT_LT(reliable.size(), points.size());
  for (const auto& p : reliable) EXPECT_GE(p.reliability, 150);
  f.flags = stereowalk::Plane<std::uint8_t>(rig.width, rig.height);
  EXPECT_TRUE(geometry::disparity_to_points(f, camera).empty());
  geometry::StereoCamera other = camera;
  other.image_width = 320;
  EXPECT_THROW(geometry::disparity_to_points(f, other), std::invalid_argument);
}

}  // namespace
