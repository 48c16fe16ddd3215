// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/perception/floor.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <stdexcept>

namespace stereowalk::perception {

namespace {

constexpr std::uint64_t mix(std::uint64_t z) {  // SplitMix64's finalizer
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Bin indices, 21 bits each (offset binary), packed into one key.
constexpr int kIndexBits = 21;
constexpr std::int64_t kIndexOffset = std::int64_t{1} << (kIndexBits - 1);
constexpr std::uint64_t kIndexMask = (std::uint64_t{1} << kIndexBits) - 1;

constexpr std::uint32_t kRefineBit = std::uint32_t{1} << 31;  // in FloorExtractor::on_grid_

std::uint64_t pack(std::int64_t a, std::int64_t b, std::int64_t c) {
  const auto field = [](std::int64_t i) {
    return static_cast<std::uint64_t>(std::clamp(i + kIndexOffset, std::int64_t{0},
                                                 static_cast<std::int64_t>(kIndexMask)));
  };
  return field(a) << (2 * kIndexBits) | field(b) << kIndexBits | field(c);
}

std::int64_t unpack(std::uint64_t key, int which) {
  return static_cast<std::int64_t>((key >> ((2 - which) * kIndexBits)) & kIndexMask) -
         kIndexOffset;
}

struct HoughParameters {
  double theta, psi, d;
};

HoughParameters parameters_of(const geometry::Plane3d& plane) {
  const Eigen::Vector3d& n = plane.normal;
  const double theta = std::asin(std::clamp(n.x(), -1.0, 1.0));
  const double phi = std::atan2(-n.z(), -n.y());
  return {theta, phi * std::cos(theta), plane.distance};
}

geometry::Plane3d plane_of(const HoughParameters& h) {
  const double c = std::cos(h.theta);
  const double phi = c > 1e-9 ? h.psi / c : 0.0;
  return {Eigen::Vector3d(std::sin(h.theta), -c * std::cos(phi), -c * std::sin(phi)), h.d};
}

// A plane in float for the per-point loops, with each point's height sigma: p = (f b / d) ray,
// so dp/dd = -p z / (f b) and sigma_h = |n.p| * z * sigma_d / (f b), |n.p| = |height - distance|.
struct FastPlane {
  Eigen::Vector3f n;
  float d;
  float sigma_per_metre2;  // sigma_d / (f b)

  FastPlane(const geometry::Plane3d& plane, double sigma_d, double fb)
      : n(plane.normal.cast<float>()),
        d(static_cast<float>(plane.distance)),
        sigma_per_metre2(static_cast<float>(sigma_d / fb)) {}
  float height(const Eigen::Vector3f& p) const { return n.dot(p) + d; }
  float sigma(const Eigen::Vector3f& p, float height) const {
    return std::abs(height - d) * p.z() * sigma_per_metre2;
  }
};

}  // namespace

const char* floor_source_name(FloorSource source) {
  switch (source) {
    case FloorSource::kExtracted: return "extracted";
    case FloorSource::kPrior: return "prior";
    case FloorSource::kRefinedPrior: return "refined-prior";
    case FloorSource::kNone: return "none";
  }
  return "?";
}

const char* point_class_name(PointClass c) {
  switch (c) {
    case PointClass::kFloor: return "floor";
    case PointClass::kObstacle: return "obstacle";
    case PointClass::kHole: return "hole";
    case PointClass::kOverhead: return "overhead";
  }
  return "?";
}

FloorExtractor::FloorExtractor(const geometry::StereoCamera& camera, FloorSettings settings)
    : camera_(camera), settings_(std::move(settings)), rng_state_(settings_.seed) {
  if (const auto problem = camera_.check())
    throw std::invalid_argument("camera: " + *problem);
  const auto& s = settings_;
  if (s.layers.empty()) throw std::invalid_argument("floor settings: no Hough layers");
  std::size_t max_samples = 0;
  for (std::size_t i = 0; i < s.layers.size(); ++i) {
    const HoughLayer& l = s.layers[i];
    const std::string name = "floor settings: layer " + std::to_string(i) + ": ";
    if (l.pixel_stride < 1) throw std::invalid_argument(name + "pixel_stride must be >= 1");
    if (!(l.angle_bin > 0) || !(l.distance_bin > 0))
      throw std::invalid_argument(name + "bin widths must be positive");
    if (i > 0 && !(l.band > 0))
      throw std::invalid_argument(name + "a finer layer needs a positive band");
    if (l.max_samples < 1 || l.stop_votes < 1)
      throw std::invalid_argument(name + "max_samples and stop_votes must be positive");
    max_samples = std::max(max_samples, static_cast<std::size_t>(l.max_samples));
  }
  if (s.candidate_peaks < 1) throw std::invalid_argument("floor settings: candidate_peaks < 1");
  if (s.slope_rows < 1) throw std::invalid_argument("floor settings: slope_rows < 1");
  if (!(s.disparity_sigma >= 0) || !(s.sigmas >= 0) || !(s.floor_tolerance >= 0) ||
      !(s.step_height >= 0) || !(s.hole_depth >= 0) || !(s.robot_height > s.step_height))
    throw std::invalid_argument(
        "floor settings: tolerances must be >= 0 and robot_height above step_height");
  if (s.refine_iterations < 0 || s.refine_stride < 1)
    throw std::invalid_argument("floor settings: refine_iterations < 0 or refine_stride < 1");
  if (s.layers.size() > 31) throw std::invalid_argument("floor settings: more than 31 layers");
  // Which coordinates lie on each layer's grid (bit i: layer i) and the refinement's.
  on_grid_.assign(static_cast<std::size_t>(std::max(camera_.image_width, camera_.image_height)), 0);
  for (std::size_t c = 0; c < on_grid_.size(); ++c) {
    for (std::size_t i = 0; i < s.layers.size(); ++i)
      if (c % static_cast<std::size_t>(s.layers[i].pixel_stride) == 0)
        on_grid_[c] |= std::uint32_t{1} << i;
    if (c % static_cast<std::size_t>(s.refine_stride) == 0) on_grid_[c] |= kRefineBit;
  }
  // Fewer than a quarter of the table in use keeps linear probing short.
  bins_.assign(std::bit_ceil(4 * max_samples), Bin{0, 0.0f, 0, 0});
  votes_.reserve(max_samples);
}

void FloorExtractor::check_pixel(const geometry::CameraPoint& p) const {
  if (p.u >= camera_.image_width || p.v >= camera_.image_height)
    throw std::invalid_argument("floor: point at pixel (" + std::to_string(p.u) + ", " +
                                std::to_string(p.v) + ") outside the camera's image");
  if (!p.position.allFinite() || !(p.position.z() > 0))
    throw std::invalid_argument("floor: point at pixel (" + std::to_string(p.u) + ", " +
                                std::to_string(p.v) + ") is not finite and in front of the camera");
}

LayerReport FloorExtractor::vote(const HoughLayer& layer,
                                 std::span<const Eigen::Vector3f> positions,
                                 std::span<const float> weights, const std::optional<Gate>& gate) {
  LayerReport report;
  report.points = static_cast<int>(positions.size());
  votes_.clear();
  if (++epoch_ == 0) {  // after 2^32 layers: no bin may look current by accident
    std::fill(bins_.begin(), bins_.end(), Bin{0, 0.0f, 0, 0});
    epoch_ = 1;
  }
  if (positions.size() < 3) return report;
  const std::uint64_t mask = bins_.size() - 1;
  const auto n = static_cast<std::uint64_t>(positions.size());
  const auto pick = [&] {
    rng_state_ = mix(rng_state_);
    return static_cast<std::size_t>(((rng_state_ >> 32) * n) >> 32);
  };
  const double min_cross = 2.0 * settings_.min_triangle_area;
  const double gate_cos = gate ? std::cos(gate->max_angle) : -2.0;
  // The peak is the heaviest bin; voting stops when it holds stop_votes votes (counted, not
  // weighed, so that a few very reliable triples cannot end the voting alone).
  float best = 0.0f;
  std::uint32_t best_count = 0;
  for (int s = 0; s < layer.max_samples; ++s) {
    ++report.samples;
    const std::size_t ia = pick(), ib = pick(), ic = pick();
    const Eigen::Vector3d a = positions[ia].cast<double>();
    const Eigen::Vector3d b = positions[ib].cast<double>();
    const Eigen::Vector3d c = positions[ic].cast<double>();
    Eigen::Vector3d normal = (b - a).cross(c - a);
    const double cross = normal.norm();
    if (!(cross >= min_cross)) continue;  // degenerate, repeated or too small a triangle
    normal /= cross;
    double d = -normal.dot(a);
    if (d < 0) {
      normal = -normal;
      d = -d;
    }
    if (gate && (normal.dot(gate->plane.normal) < gate_cos ||
                 std::abs(d - gate->plane.distance) > gate->max_distance_error)) {
      ++report.gated;
      continue;  // a plane ruled out as the floor: a wall, a box side
    }
    const HoughParameters h = parameters_of({normal, d});
    // The triple's weight: the geometric mean of its reliabilities (their product let a few
    // very reliable points outvote a poorly textured floor).
    const float w = std::cbrt(weights[ia] * weights[ib] * weights[ic]);
    if (!(w > 0)) continue;
    const auto index = [](double x) {  // clamped before the cast: pack saturates anyway
      return static_cast<std::int64_t>(std::clamp(std::floor(x), -2.0 * kIndexOffset,
                                                  2.0 * kIndexOffset));
    };
    const std::uint64_t key = pack(index(h.theta / layer.angle_bin),
                                   index(h.psi / layer.angle_bin), index(h.d / layer.distance_bin));
    votes_.push_back({static_cast<float>(h.theta), static_cast<float>(h.psi),
                      static_cast<float>(h.d), w, key});
    ++report.votes;
    std::uint64_t slot = mix(key) & mask;
    while (bins_[slot].epoch == epoch_ && bins_[slot].key != key) slot = (slot + 1) & mask;
    Bin& bin = bins_[slot];
    if (bin.epoch != epoch_) bin = {key, 0.0f, 0, epoch_};
    bin.weight += w;
    ++bin.count;
    if (bin.weight >= best) {
      best = bin.weight;
      best_count = bin.count;
    }
    if (best_count >= static_cast<std::uint32_t>(layer.stop_votes)) {
      report.stopped = true;
      break;
    }
  }
  report.peak_votes = static_cast<int>(best_count);
  return report;
}

std::vector<FloorExtractor::Peak> FloorExtractor::peaks(int count) const {
  // The bins that got votes, strongest first.
  const std::uint64_t mask = bins_.size() - 1;
  const auto weight_of = [&](std::uint64_t key) {
    std::uint64_t slot = mix(key) & mask;
    while (bins_[slot].key != key || bins_[slot].epoch != epoch_) slot = (slot + 1) & mask;
    return bins_[slot].weight;
  };
  std::vector<std::pair<float, std::uint64_t>> bins;
  bins.reserve(votes_.size());
  for (const Vote& v : votes_) bins.emplace_back(weight_of(v.key), v.key);
  std::sort(bins.begin(), bins.end(), [](const auto& x, const auto& y) {
    return x.first != y.first ? x.first > y.first : x.second < y.second;
  });
  bins.erase(std::unique(bins.begin(), bins.end()), bins.end());

  const auto near = [](std::uint64_t k1, std::uint64_t k2, std::int64_t angle_radius,
                        std::int64_t distance_radius) {
    for (int i = 0; i < 3; ++i)
      if (std::abs(unpack(k1, i) - unpack(k2, i)) > (i < 2 ? angle_radius : distance_radius))
        return false;
    return true;
  };
  std::vector<Peak> result;
  std::vector<std::uint64_t> taken;
  for (const auto& bin : bins) {
    const std::uint64_t key = bin.second;  // (a structured binding cannot be captured in C++17)
    const float weight = bin.first;
    if (static_cast<int>(result.size()) >= count) break;
    if (std::any_of(taken.begin(), taken.end(),
                    [&](std::uint64_t k) { return near(k, key, 2, 1); }))
      continue;  // a shoulder of a stronger peak (a box top two bins up is a plane of its own)
    taken.push_back(key);
    // The peak: the weighted mean of the votes in the bin and its 26 neighbours.
    double sw = 0, st = 0, sp = 0, sd = 0;
    for (const Vote& v : votes_)
      if (near(v.key, key, 1, 1)) {
        sw += v.weight;
        st += v.weight * v.theta;
        sp += v.weight * v.psi;
        sd += v.weight * v.d;
      }
    result.push_back({plane_of({st / sw, sp / sw, sd / sw}), weight});
  }
  return result;
}

FloorEstimate FloorExtractor::extract(std::span<const geometry::CameraPoint> points,
                                      const std::optional<KinematicPrior>& prior) {
  FloorEstimate estimate;
  rng_state_ = settings_.seed;  // the same points give the same plane
  std::optional<geometry::Plane3d> plane;
  for (const geometry::CameraPoint& p : points) check_pixel(p);
  for (std::size_t li = 0; li < settings_.layers.size(); ++li) {
    const HoughLayer& layer = settings_.layers[li];
    layer_positions_.clear();
    layer_weights_.clear();
    const std::uint32_t bit = std::uint32_t{1} << li;
    const auto band = static_cast<float>(layer.band);
    const std::optional<FastPlane> fast =
        plane ? std::optional<FastPlane>(std::in_place, *plane, 0.0, 1.0) : std::nullopt;
    const auto max_depth = static_cast<float>(settings_.max_vote_depth);
    for (const geometry::CameraPoint& p : points) {
      if ((on_grid_[p.u] & on_grid_[p.v] & bit) == 0 || p.position.z() > max_depth) continue;
      if (fast && std::abs(fast->height(p.position)) > band) continue;
      layer_positions_.push_back(p.position);
      layer_weights_.push_back(static_cast<float>(p.reliability) / 255.0f);
    }
    // Votes count only for planes near what is known: on the first layer the prior (so that
    // walls and box sides, which may hold more points than the floor, neither stop the voting
    // nor crowd the floor out of the peaks), on finer layers the coarser layer's plane (the
    // parameter window narrows with the bins; a wall's foot within the band cannot take over).
    std::optional<Gate> gate;
    if (li == 0 && prior)
      gate = Gate{prior->floor, prior->max_normal_angle, prior->max_height_error};
    else if (li > 0 && plane)
      gate = Gate{*plane, 3.0 * settings_.layers[li - 1].angle_bin, layer.band};
    estimate.layers.push_back(vote(layer, layer_positions_, layer_weights_, gate));
    if (li == 0 && estimate.layers.back().votes > 0 &&
        estimate.layers.back().peak_votes < settings_.min_peak_votes) {
      estimate.note = "the votes did not concentrate (a peak of " +
                      std::to_string(estimate.layers.back().peak_votes) + " of " +
                      std::to_string(estimate.layers.back().votes) + " votes)";
      break;
    }
    if (estimate.layers.back().votes == 0) {
      if (li == 0) {
        estimate.note = estimate.layers.back().gated > 0
                            ? "no plane agreed with the prior (" +
                                  std::to_string(estimate.layers.back().gated) +
                                  " triples voted for planes it rules out)"
                            : "too few points for a plane (" +
                                  std::to_string(layer_positions_.size()) + " in the first layer)";
        break;
      }
      continue;  // keep the coarser layer's plane
    }
    if (li > 0) {
      plane = peaks(1).front().plane;
      continue;
    }
    // The first layer: of the strong planes that agree with the prior and hold enough points,
    // the strongest, or a lower one parallel to it (the floor under a box top that is level
    // and only a few cm up, which the prior cannot tell apart).
    const double floor_band = settings_.layers.size() > 1 ? settings_.layers[1].band : 0.05;
    std::string rejected;
    int rejections = 0;
    std::optional<Peak> strongest;
    for (const Peak& candidate : peaks(settings_.candidate_peaks)) {
      char why[160] = "";
      if (prior) {
        const double angle = geometry::normal_angle(candidate.plane, prior->floor);
        const double dh = candidate.plane.distance - prior->floor.distance;
        if (angle > prior->max_normal_angle || std::abs(dh) > prior->max_height_error)
          std::snprintf(why, sizeof why, "a plane %.1f deg and %.0f mm off the prior",
                        angle * 180 / std::numbers::pi, dh * 1000);
      }
      if (why[0] == '\0') {
        std::size_t on_plane = 0;
        for (const Eigen::Vector3f& p : layer_positions_)
          on_plane += std::abs(candidate.plane.height(p.cast<double>())) <= floor_band;
        if (static_cast<double>(on_plane) <
            settings_.min_floor_fraction * static_cast<double>(layer_positions_.size()))
          std::snprintf(why, sizeof why, "a plane holding only %zu of %zu points", on_plane,
                        layer_positions_.size());
      }
      if (why[0] == '\0') {
        if (!strongest) {
          strongest = candidate;
          plane = candidate.plane;
        } else if (candidate.weight >= settings_.lowest_plane_ratio * strongest->weight &&
                   geometry::normal_angle(candidate.plane, strongest->plane) <
                       2.0 * layer.angle_bin &&
                   candidate.plane.distance > plane->distance) {
          plane = candidate.plane;
        }
        continue;
      }
      if (++rejections <= 3) rejected += (rejected.empty() ? "" : "; ") + std::string(why);
    }
    if (rejections > 3) rejected += "; " + std::to_string(rejections - 3) + " more";
    if (!plane) {
      estimate.note =
          "no plane agreed: " + (rejected.empty() ? std::string("none found") : rejected);
      break;
    }
  }
  if (plane) {
    estimate.source = FloorSource::kExtracted;
    estimate.hough_floor = *plane;
    for (int i = 0; i < settings_.refine_iterations; ++i) plane = refine(points, *plane);
    estimate.floor = *plane;
    estimate.inlier_fraction = inlier_fraction(points, estimate.floor);
  }
  // A plane that explains fewer points than the prior is not the floor (a poorly textured floor
  // lets a mixture of surfaces win the votes): the prior, refined on the points where that
  // explains more, stands instead.
  if (prior) {
    const double prior_fraction = inlier_fraction(points, prior->floor);
    // (By a clear margin: a good Hough plane and a good prior explain the same points to within
    // noise.)
    if (!plane || prior_fraction > estimate.inlier_fraction + settings_.prior_inlier_margin) {
      if (plane)
        estimate.note = "the Hough plane explains fewer points than the prior (" +
                        std::to_string(estimate.inlier_fraction) + " against " +
                        std::to_string(prior_fraction) + ")";
      estimate.source = FloorSource::kPrior;
      estimate.floor = prior->floor;
      estimate.inlier_fraction = prior_fraction;
      geometry::Plane3d refined = prior->floor;
      for (int i = 0; i < settings_.refine_iterations; ++i) refined = refine(points, refined);
      const double refined_fraction = inlier_fraction(points, refined);
      if (!points.empty() && settings_.refine_iterations > 0 &&
          refined_fraction > prior_fraction &&
          geometry::normal_angle(refined, prior->floor) <= prior->max_normal_angle &&
          std::abs(refined.distance - prior->floor.distance) <= prior->max_height_error) {
        estimate.source = FloorSource::kRefinedPrior;
        estimate.floor = refined;
        estimate.inlier_fraction = refined_fraction;
      }
    }
  }
  return estimate;
}

double FloorExtractor::inlier_fraction(std::span<const geometry::CameraPoint> points,
                                       const geometry::Plane3d& plane) const {
  if (points.empty()) return 0.0;
  const FastPlane floor(plane, settings_.disparity_sigma, camera_.fx * camera_.baseline);
  const auto tolerance = static_cast<float>(settings_.floor_tolerance);
  const auto sigmas = static_cast<float>(settings_.sigmas);
  std::size_t inliers = 0;
  for (const geometry::CameraPoint& p : points) {
    const float height = floor.height(p.position);
    inliers += std::abs(height) <= std::max(tolerance, sigmas * floor.sigma(p.position, height));
  }
  return static_cast<double>(inliers) / static_cast<double>(points.size());
}

geometry::Plane3d FloorExtractor::refine(std::span<const geometry::CameraPoint> points,
                                         const geometry::Plane3d& plane) const {
  // Weighted total least squares, robust: each point weighs its reliability over its height
  // variance (so the near floor, sigma_h growing with depth squared, dominates), times Tukey's
  // biweight of its height in sigmas (so the foot of a box or a wall, just above the floor,
  // fades out instead of pulling the plane up).
  const FastPlane fast(plane, settings_.disparity_sigma, camera_.fx * camera_.baseline);
  const auto cutoff = static_cast<float>(settings_.sigmas);
  double sw = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  for (const geometry::CameraPoint& cp : points) {
    if ((on_grid_[cp.u] & on_grid_[cp.v] & kRefineBit) == 0) continue;
    const float height = fast.height(cp.position);
    const float sigma = std::max(fast.sigma(cp.position, height), 1e-3f);
    const float r = height / (cutoff * sigma);
    if (!(std::abs(r) < 1.0f)) continue;
    const float tukey = (1 - r * r) * (1 - r * r);
    const double w = cp.reliability * tukey / (sigma * sigma);
    const double x = cp.position.x(), y = cp.position.y(), z = cp.position.z();
    sw += w;
    sx += w * x;
    sy += w * y;
    sz += w * z;
    sxx += w * x * x;
    sxy += w * x * y;
    sxz += w * x * z;
    syy += w * y * y;
    syz += w * y * z;
    szz += w * z * z;
  }
  if (!(sw > 0)) return plane;
  const Eigen::Vector3d centroid = Eigen::Vector3d(sx, sy, sz) / sw;
  Eigen::Matrix3d second;
  second << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
  const Eigen::Matrix3d covariance = second / sw - centroid * centroid.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  Eigen::Vector3d n = eigen.eigenvectors().col(0);  // smallest eigenvalue first
  if (n.dot(plane.normal) < 0) n = -n;
  const geometry::Plane3d refined{n, -n.dot(centroid)};
  // A refinement that wanders off (too few points, a degenerate spread) is not taken.
  if (!(refined.distance > 0) || geometry::normal_angle(refined, plane) > 0.05) return plane;
  return refined;
}

std::vector<FloorPoint> FloorExtractor::classify(std::span<const geometry::CameraPoint> points,
                                                 const geometry::Plane3d& floor) {
  std::vector<FloorPoint> out;
  classify(points, floor, out);
  return out;
}

void FloorExtractor::classify(std::span<const geometry::CameraPoint> points,
                              const geometry::Plane3d& floor, std::vector<FloorPoint>& out) {
  const FloorSettings& s = settings_;
  const int w = camera_.image_width, h = camera_.image_height;
  index_image_.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), -1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const geometry::CameraPoint& p = points[i];
    check_pixel(p);
    index_image_[static_cast<std::size_t>(p.v) * w + p.u] = static_cast<std::int32_t>(i);
  }
  const Eigen::Isometry3f floor_from_camera = geometry::floor_from_camera(floor).cast<float>();
  const FastPlane fast(floor, s.disparity_sigma, camera_.fx * camera_.baseline);
  const auto sigmas = static_cast<float>(s.sigmas);
  const auto robot_height = static_cast<float>(s.robot_height);
  const auto hole_depth = static_cast<float>(s.hole_depth);
  const auto step_height = static_cast<float>(s.step_height);
  const auto weak_height = static_cast<float>(s.weak_height);
  const auto weak_sigmas = static_cast<float>(s.weak_sigmas);
  const auto steep_slope = static_cast<float>(s.steep_slope);
  out.resize(points.size());
  weak_.assign(points.size(), 0);
  grow_.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const geometry::CameraPoint& cp = points[i];
    const Eigen::Vector3f& p = cp.position;
    const float height = fast.height(p);
    const float sigma = fast.sigma(p, height);
    PointClass c = PointClass::kFloor;
    if (height > robot_height) {
      c = PointClass::kOverhead;
    } else if (height < -std::max(hole_depth, sigmas * sigma)) {
      c = PointClass::kHole;
    } else if (height > std::max(step_height, sigmas * sigma)) {
      c = PointClass::kObstacle;
    } else if (cp.v + s.slope_rows < h) {
      const std::int32_t below =
          index_image_[static_cast<std::size_t>(cp.v + s.slope_rows) * w + cp.u];
      if (below >= 0) {
        const Eigen::Vector3f& q = points[below].position;
        const float height_q = fast.height(q);
        const float rise = height - height_q;
        const float run = ((p - q) - fast.n * rise).norm();
        const float sigma_q = fast.sigma(q, height_q);
        if (rise > steep_slope * run &&
            rise > sigmas * std::sqrt(sigma * sigma + sigma_q * sigma_q))
          c = PointClass::kObstacle;
      }
    }
    if (c == PointClass::kObstacle) grow_.push_back(static_cast<std::int32_t>(i));
    if (c == PointClass::kFloor && height > std::max(weak_height, weak_sigmas * sigma))
      weak_[i] = 1;
    out[i] = {floor_from_camera * p, c};
  }
  // Hysteresis: obstacles take in the weak points they touch, depth first.
  while (!grow_.empty()) {
    const std::int32_t i = grow_.back();
    grow_.pop_back();
    const int u = points[i].u, v = points[i].v;
    const int neighbours[4][2] = {{u - 1, v}, {u + 1, v}, {u, v - 1}, {u, v + 1}};
    for (const auto& [nu, nv] : neighbours) {
      if (nu < 0 || nv < 0 || nu >= w || nv >= h) continue;
      const std::int32_t j = index_image_[static_cast<std::size_t>(nv) * w + nu];
      if (j < 0 || weak_[j] == 0) continue;
      weak_[j] = 0;
      out[j].point_class = PointClass::kObstacle;
      grow_.push_back(j);
    }
  }
}

}  // namespace stereowalk::perception
