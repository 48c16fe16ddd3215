// SPDX-License-Identifier: Apache-2.0
// The floor plane by randomized Hough transform (paper, section V) and the classification of
// every 3D point as floor, obstacle or hole by its height above that plane.
//
// Extraction, as the paper's figure 5: the points form a multi-layer image (layer k keeps every
// stride-th pixel; coarse layers first). At each layer, triples of random points vote for the
// plane through them in the parameter space (theta, phi*cos(theta), d), each vote weighted by the
// three points' reliability; voting stops when the peak bin holds enough weight (or after a
// sample budget), and the peak is the weighted mean of the votes around the peak bin. The
// coarsest layer votes over the whole parameter space; each finer layer uses only the points
// near the plane found so far, with finer bins. With a kinematic prior (the floor as the joint
// angles put it), the coarsest layer only counts votes for planes that agree with it; of its
// strongest planes the strongest is the floor, unless a strong one lies parallel below it (the
// paper takes the strongest: a box top a few cm up, level like the floor, can be stronger);
// without a prior the same among all planes.
//
// Parameters of a plane with unit normal n (turned to the camera), camera frame x right, y down,
// z forward: theta = asin(n.x) and phi = atan2(-n.z, -n.y). For a camera with no roll these are
// 0 and its pitch (positive looking down); a roll r at pitch p gives theta = -asin(sin r cos p).
// A level camera's floor is the origin of the (theta, phi) chart, far from its seam at
// phi = +-pi and its poles at theta = +-pi/2 (planes facing sideways); phi*cos(theta) makes bins
// of equal solid angle (sinusoidal projection): the paper's "fairness of voting". d is the
// camera's distance to the plane.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stereowalk/geometry/plane.hpp"
#include "stereowalk/geometry/stereo_camera.hpp"

namespace stereowalk::perception {

// The floor as kinematics puts it, and how far the extracted plane may be from it and still be
// the floor. Joint sensors off by 2 degrees each add up to 9 degrees at the camera over the
// humanoid's chain (ankle, knee, hip, neck), but barely move its height; so the angle is loose
// (walls and box sides stay out: they are near 90 degrees off) and the height is tight (box tops
// stand their height off).
struct KinematicPrior {
  geometry::Plane3d floor;
  double max_normal_angle = 0.26;  // radians (15 degrees)
  double max_height_error = 0.03;  // metres
};

// One layer of the multi-layer image and its voting.
struct HoughLayer {
  int pixel_stride = 1;       // the layer's points: pixels with u and v multiples of this
  double angle_bin = 0.01;    // radians, bin width of theta and phi*cos(theta)
  double distance_bin = 0.005;  // metres, bin width of d
  double band = 0.0;          // metres: only points this close to the previous layer's plane
                              // take part (the first layer: 0 = all points)
  int stop_votes = 40;        // stop voting once the peak (heaviest) bin holds this many votes
  int max_samples = 2000;     // triples drawn at most
};

struct FloorSettings {
  std::vector<HoughLayer> layers = {
      {8, 0.035, 0.02, 0.0, 25, 3000},    // 2 degrees, 2 cm over all points
      {4, 0.009, 0.005, 0.05, 40, 1500},  // 0.5 degree, 5 mm within 5 cm of the plane
      {2, 0.0035, 0.002, 0.02, 60, 2000},  // 0.2 degree, 2 mm within 2 cm
  };
  double min_triangle_area = 2e-3;  // m^2: smaller triangles give too uncertain a normal
  // Points deeper than this do not vote: beyond, a tenth of a pixel of disparity is decimetres
  // (the paper leaves out 2 m and more).
  double max_vote_depth = 4.0;  // metres
  // No floor is found when the first layer's peak holds fewer votes than this: the votes are
  // noise (a floor too poor in texture, or hidden).
  int min_peak_votes = 8;
  // The prior replaces a Hough plane that explains fewer of the points than it does by more
  // than this fraction.
  double prior_inlier_margin = 0.02;
  int candidate_peaks = 8;          // strongest planes of the first layer checked against the prior
  // A plane parallel to the strongest agreeing one and below it (the floor under a box top)
  // is taken instead when it holds at least this fraction of the strongest one's votes.
  double lowest_plane_ratio = 0.3;
  double min_floor_fraction = 0.05; // the floor must hold this fraction of the first layer's points
  std::uint64_t seed = 1;           // the random triples: the same seed, the same plane
  // Beyond the paper: weighted least-squares passes over the points near the Hough plane
  // (weights: reliability / sigma_h^2). 0 keeps the paper's weighted-mean peak as the result.
  int refine_iterations = 2;
  int refine_stride = 2;  // over the pixels with u and v multiples of this (a quarter by default)

  // Classification. Each point's height above the floor is uncertain by its disparity's noise
  // (disparity_sigma pixels) seen along the normal: sigma_h = |n.p| / disparity * sigma_d.
  // The default is what the engine model measures on the rendered scenes' floors (0.08 px near,
  // 0.11 px beyond 1.5 m).
  double disparity_sigma = 0.1;   // pixels
  double sigmas = 3.0;            // how many sigma_h a height must stand out to count
  double floor_tolerance = 0.01;  // metres: |height| within max(this, sigmas * sigma_h) is floor
  double step_height = 0.02;      // metres: obstacles stand above this (the robot steps over less)
  double hole_depth = 0.02;       // metres: holes lie below -this
  double robot_height = 0.6;      // metres: points higher are overhead, no obstacle to walking
  // A steep surface (a box's side) is an obstacle even where it is still low: a point whose
  // height rises over the point `slope_rows` image rows below it by more than `steep_slope`
  // times the horizontal run between them (and by more than `sigmas` of the noise).
  int slope_rows = 3;
  double steep_slope = 1.0;
  // Hysteresis, as edges are traced: a point above max(weak_height, weak_sigmas * sigma_h) is an
  // obstacle too when it touches (4-connected in the image, through such points) one of the
  // above. This takes in a box's lower side down to a few millimetres without letting floor
  // noise far from any obstacle through.
  double weak_height = 0.005;  // metres
  double weak_sigmas = 1.5;
};

// What one layer did.
struct LayerReport {
  int points = 0;          // that took part
  int samples = 0;         // triples drawn
  int votes = 0;           // triples that voted (others were degenerate or gated)
  int gated = 0;           // triples whose plane was ruled out (first layer: by the prior;
                           // finer layers: too far from the coarser layer's plane)
  int peak_votes = 0;      // in the peak bin when voting stopped
  bool stopped = false;    // by the stopping criterion (else the sample budget ran out)
};

enum class FloorSource : std::uint8_t {
  kExtracted,  // the Hough plane, agreeing with the prior (or no prior given)
  kPrior,      // no extracted plane agreed with the prior (or explained as many points): the
               // prior stands
  kRefinedPrior,  // as kPrior, but the prior refined on the points explains more of them
  kNone,       // too few points and no prior
};
const char* floor_source_name(FloorSource source);

struct FloorEstimate {
  FloorSource source = FloorSource::kNone;
  geometry::Plane3d floor;       // valid unless source is kNone
  geometry::Plane3d hough_floor;  // extracted: the Hough peak before refinement
  double inlier_fraction = 0;    // of all points, within floor tolerance of the plane
  std::vector<LayerReport> layers;
  std::string note;  // why the prior stood, or why there is no floor
};

enum class PointClass : std::uint8_t { kFloor, kObstacle, kHole, kOverhead };
const char* point_class_name(PointClass c);

// A point in floor coordinates (geometry::floor_from_camera: z up, x the view direction).
struct FloorPoint {
  Eigen::Vector3f position;  // metres; z is the height above the floor
  PointClass point_class = PointClass::kFloor;
};

// Extracts the floor of one camera's frames. Holds the voting tables between frames, so that a
// frame allocates nothing once warmed up. One per thread.
class FloorExtractor {
 public:
  // The camera gives the image size (the steep-surface test's neighbours) and fx * baseline
  // (each point's sigma_h). Throws std::invalid_argument for a camera StereoCamera::check
  // refuses or settings that cannot work (no layers, strides or bins not positive, a finer layer
  // without a band), naming the setting.
  explicit FloorExtractor(const geometry::StereoCamera& camera, FloorSettings settings = {});

  // The points as geometry::disparity_to_points gives them (any subset, any order). Throws
  // std::invalid_argument for a point whose pixel lies outside the camera's image or whose
  // position is not finite with z > 0.
  FloorEstimate extract(std::span<const geometry::CameraPoint> points,
                        const std::optional<KinematicPrior>& prior);

  // Every point in floor coordinates with its class, in the order given. Throws as extract.
  std::vector<FloorPoint> classify(std::span<const geometry::CameraPoint> points,
                                   const geometry::Plane3d& floor);
  // The same into `out` (resized; its capacity is reused frame after frame).
  void classify(std::span<const geometry::CameraPoint> points, const geometry::Plane3d& floor,
                std::vector<FloorPoint>& out);

  const FloorSettings& settings() const { return settings_; }

 private:
  struct Vote {
    float theta, psi, d, weight;
    std::uint64_t key;
  };
  struct Bin {
    std::uint64_t key;
    float weight;
    std::uint32_t count;
    std::uint32_t epoch;
  };
  struct Peak {
    geometry::Plane3d plane;
    double weight;
  };
  struct Gate {  // votes count only for planes this close to `plane`
    geometry::Plane3d plane;
    double max_angle;           // radians
    double max_distance_error;  // metres
  };
  LayerReport vote(const HoughLayer& layer, std::span<const Eigen::Vector3f> positions,
                   std::span<const float> weights, const std::optional<Gate>& gate);
  std::vector<Peak> peaks(int count) const;  // strongest first, shoulders suppressed
  geometry::Plane3d refine(std::span<const geometry::CameraPoint> points,
                           const geometry::Plane3d& plane) const;
  double inlier_fraction(std::span<const geometry::CameraPoint> points,
                         const geometry::Plane3d& plane) const;

  geometry::StereoCamera camera_;
  FloorSettings settings_;
  std::uint64_t rng_state_;
  std::vector<Vote> votes_;
  std::vector<Bin> bins_;  // open addressing, power-of-two size; `epoch` marks this layer's
  std::uint32_t epoch_ = 0;
  std::vector<Eigen::Vector3f> layer_positions_;
  std::vector<float> layer_weights_;
  void check_pixel(const geometry::CameraPoint& p) const;  // throws outside the image

  std::vector<std::uint32_t> on_grid_;     // per coordinate: bit i set on layer i's grid
  std::vector<std::int32_t> index_image_;  // classify: pixel -> point index, -1 for none
  std::vector<std::uint8_t> weak_;         // classify: point may join an obstacle
  std::vector<std::int32_t> grow_;         // classify: obstacle points still to grow from
};

}  // namespace stereowalk::perception
