// SPDX-License-Identifier: Apache-2.0
// Time per 352x288 frame of the host's floor stage on the default scene (matched by the engine
// model): disparity to points, the speckle and edge-band filters, the randomized Hough
// transform (with and without the least-squares refinement), classification, all of it
// together; beside PCL's RANSAC plane segmentation on the same points where PCL is installed.
// And one registration of two views across a landing (the nav loop runs three at the first
// frame after each landing).
// Run: build/release/bench/bench_floor
#include <benchmark/benchmark.h>

#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/perception/edge_filter.hpp"
#include "stereowalk/perception/floor.hpp"
#include "stereowalk/perception/speckle_filter.hpp"
#include "stereowalk/perception/view_registration.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

#ifdef STEREOWALK_HAS_PCL
#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>
#endif

namespace {

namespace geometry = stereowalk::geometry;
namespace perception = stereowalk::perception;
namespace scene = stereowalk::scene;

struct Frame {
  geometry::StereoCamera camera;
  stereowalk::hls::DisparityFrame disparity;
  std::vector<geometry::CameraPoint> points;
};

const Frame& frame() {
  static const Frame f = [] {
    Frame r;
    const scene::CameraRig rig = scene::make_head_rig();
    const auto pair = scene::render(scene::make_scene("default"), rig, {}, 1);
    r.disparity = stereowalk::hls::compute_disparity(pair.left, pair.right,
                                                     stereowalk::hls::EngineParams::defaults());
    r.camera = scene::stereo_camera(rig, 0.45, std::numbers::pi / 6);
    r.points = geometry::disparity_to_points(r.disparity, r.camera);
    return r;
  }();
  return f;
}

perception::KinematicPrior prior() {
  return {geometry::plane_below(0.46, 0.53)};  // a couple of degrees and centimetres off
}

void BM_DisparityToPoints(benchmark::State& state) {
  const Frame& f = frame();
  std::vector<geometry::CameraPoint> points;
  for (auto _ : state) {
    geometry::disparity_to_points(f.disparity, f.camera, 0, points);
    benchmark::DoNotOptimize(points.data());
  }
  state.counters["points"] = static_cast<double>(f.points.size());
}
BENCHMARK(BM_DisparityToPoints)->Unit(benchmark::kMillisecond);

void BM_ExtractFloor(benchmark::State& state) {
  const Frame& f = frame();
  perception::FloorSettings settings;
  settings.refine_iterations = static_cast<int>(state.range(0));
  perception::FloorExtractor extractor(f.camera, settings);
  for (auto _ : state) benchmark::DoNotOptimize(extractor.extract(f.points, prior()));
  state.SetLabel(state.range(0) == 0 ? "Hough only (paper)" : "Hough + least squares");
}
BENCHMARK(BM_ExtractFloor)->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_Classify(benchmark::State& state) {
  const Frame& f = frame();
  perception::FloorExtractor extractor(f.camera);
  const auto floor = extractor.extract(f.points, prior()).floor;
  std::vector<perception::FloorPoint> classified;
  for (auto _ : state) {
    extractor.classify(f.points, floor, classified);
    benchmark::DoNotOptimize(classified.data());
  }
}
BENCHMARK(BM_Classify)->Unit(benchmark::kMillisecond);

// The whole floor stage of one frame: extraction and classification.
void BM_ExtractAndClassify(benchmark::State& state) {
  const Frame& f = frame();
  perception::FloorExtractor extractor(f.camera);
  std::vector<perception::FloorPoint> classified;
  for (auto _ : state) {
    const auto e = extractor.extract(f.points, prior());
    extractor.classify(f.points, e.floor, classified);
    benchmark::DoNotOptimize(classified.data());
  }
}
BENCHMARK(BM_ExtractAndClassify)->Unit(benchmark::kMillisecond);

void BM_EdgeFilter(benchmark::State& state) {
  const Frame& f = frame();
  perception::EdgeFilter edges(f.camera);
  std::vector<geometry::CameraPoint> kept;
  for (auto _ : state) {
    edges.apply(f.points, kept);
    benchmark::DoNotOptimize(kept.data());
  }
}
BENCHMARK(BM_EdgeFilter)->Unit(benchmark::kMillisecond);

void BM_SpeckleFilter(benchmark::State& state) {
  const Frame& f = frame();
  perception::SpeckleFilter speckles(f.camera);
  std::vector<geometry::CameraPoint> kept;
  for (auto _ : state) {
    speckles.apply(f.points, kept);
    benchmark::DoNotOptimize(kept.data());
  }
}
BENCHMARK(BM_SpeckleFilter)->Unit(benchmark::kMillisecond);

// What the host does per frame from the decoded disparity: points, speckles, edge bands,
// floor, classes (as the nav loop does).
void BM_FloorStage(benchmark::State& state) {
  const Frame& f = frame();
  perception::FloorExtractor extractor(f.camera);
  perception::SpeckleFilter speckles(f.camera);
  perception::EdgeFilter edges(f.camera);
  std::vector<geometry::CameraPoint> all, unspeckled, points;
  std::vector<perception::FloorPoint> classified;
  for (auto _ : state) {
    geometry::disparity_to_points(f.disparity, f.camera, 0, all);
    speckles.apply(all, unspeckled);
    edges.apply(unspeckled, points);
    const auto e = extractor.extract(points, prior());
    extractor.classify(points, e.floor, classified);
    benchmark::DoNotOptimize(classified.data());
  }
}
BENCHMARK(BM_FloorStage)->Unit(benchmark::kMillisecond);

// A random scene seen before and after a step: 5 cm on, the head panned 2 degrees, the robot
// slipped 0.5 degree about its foot.
void BM_RegisterViews(benchmark::State& state) {
  struct Views {
    geometry::StereoCamera camera;
    stereowalk::Plane<float> a, b;
    scene::CameraRig rig_a, rig_b;
  };
  static const Views v = [] {
    Views r;
    const scene::World world = scene::make_random_scene(3);
    r.rig_a = scene::make_head_rig(0.45, std::numbers::pi / 6, 0, 0, 0);
    r.rig_b = scene::make_head_rig(0.45, std::numbers::pi / 6, 0.05, 0, 0.035);
    scene::CameraRig slipped = r.rig_b;
    slipped.world_from_left =
        Eigen::Isometry3d(Eigen::AngleAxisd(0.0087, Eigen::Vector3d::UnitZ())) *
        r.rig_b.world_from_left;
    const auto disparity = [&](const scene::CameraRig& rig) {
      const auto pair = scene::render(world, rig, {}, 1);
      return stereowalk::hls::disparity_to_float(stereowalk::hls::compute_disparity(
          pair.left, pair.right, stereowalk::hls::EngineParams::defaults()));
    };
    r.a = disparity(r.rig_a);
    r.b = disparity(slipped);
    r.camera = scene::stereo_camera(r.rig_a, 0.45, std::numbers::pi / 6);
    return r;
  }();
  perception::ViewRegistration r;
  for (auto _ : state) {
    r = perception::register_views(v.a, v.rig_a.world_from_left, v.b, v.rig_b.world_from_left,
                                   v.camera, Eigen::Vector2d::Zero());
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = r.points;
  state.counters["accepted"] = r.accepted;
}
BENCHMARK(BM_RegisterViews)->Unit(benchmark::kMillisecond);

#ifdef STEREOWALK_HAS_PCL
void BM_PclRansacPlane(benchmark::State& state) {
  const Frame& f = frame();
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : f.points) cloud->push_back({p.position.x(), p.position.y(), p.position.z()});
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(0.01);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  for (auto _ : state) {
    seg.segment(inliers, coefficients);
    benchmark::DoNotOptimize(coefficients);
  }
  state.counters["inliers"] = static_cast<double>(inliers.indices.size());
}
BENCHMARK(BM_PclRansacPlane)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

BENCHMARK_MAIN();
