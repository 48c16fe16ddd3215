// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/perception/view_registration.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace stereowalk::perception {

namespace {

bool has_disparity(float d) { return std::isfinite(d) && d > 0; }

Eigen::Isometry3d correction_of(double yaw, const Eigen::Vector2d& shift,
                                const Eigen::Vector2d& pivot) {
  Eigen::Isometry3d c = Eigen::Isometry3d::Identity();
  c.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d p(pivot.x(), pivot.y(), 0);
  c.translation() = p + Eigen::Vector3d(shift.x(), shift.y(), 0) - c.linear() * p;
  return c;
}

// B's disparity at (u, v): bilinear between four measured pixels, else the nearest if measured,
// else none (NaN).
float disparity_at(const Plane<float>& d, double u, double v) {
  const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
  const float tx = static_cast<float>(u - x0), ty = static_cast<float>(v - y0);
  const float a = d.at(x0, y0), b = d.at(x0 + 1, y0), c = d.at(x0, y0 + 1),
              e = d.at(x0 + 1, y0 + 1);
  if (has_disparity(a) && has_disparity(b) && has_disparity(c) && has_disparity(e))
    return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + e * tx) * ty;
  const float nearest = d.at(tx < 0.5f ? x0 : x0 + 1, ty < 0.5f ? y0 : y0 + 1);
  return has_disparity(nearest) ? nearest : std::numeric_limits<float>::quiet_NaN();
}

struct Evaluation {
  double cost = 0;  // mean truncated residual
  int inside = 0;   // points that landed inside B's image
};

}  // namespace

Eigen::Isometry3d ViewRegistration::correction() const { return correction_of(yaw, shift, pivot); }

namespace {

// A's points against B's disparity: the correction of B's pose.
ViewRegistration one_way(const Plane<float>& disparity_a, const Eigen::Isometry3d& world_from_a,
                         const Plane<float>& disparity_b, const Eigen::Isometry3d& world_from_b,
                         const geometry::StereoCamera& camera, const Eigen::Vector2d& pivot,
                         const ViewRegistrationSettings& s) {
  ViewRegistration out;
  out.pivot = pivot;
  // A's points on the near side of a depth edge across the rows (the floor's disparity is the
  // same whatever way the robot faces, and so is a face's along its row: only the edges pin the
  // turn; the far side is hidden or shown as the camera moves).
  std::vector<Eigen::Vector3d> edge_points;
  const int w = disparity_a.width(), h = disparity_a.height(), reach = s.edge_reach;
  for (int v = 0; v < h; ++v) {
    const float* row = disparity_a.row(v);
    for (int u = reach; u < w - reach; ++u) {
      if (!has_disparity(row[u])) continue;
      bool near_edge = false;
      for (int k = -reach; k <= reach && !near_edge; ++k)
        near_edge = k != 0 && has_disparity(row[u + k]) && row[u] - row[u + k] >= s.edge_jump;
      if (near_edge) edge_points.push_back(camera.back_project(u, v, row[u]));
    }
  }
  std::vector<Eigen::Vector3d> a;
  const std::size_t stride =
      1 + edge_points.size() / static_cast<std::size_t>(s.max_points);
  for (std::size_t i = 0; i < edge_points.size(); i += stride) a.push_back(edge_points[i]);
  if (a.empty()) return out;

  const double umax = camera.image_width - 1.0, vmax = camera.image_height - 1.0;
  const double fb = camera.fx * camera.baseline;
  const float tau = s.truncation;
  // The mean truncated residual at a turn and shift, plus the shift's prior. Given a bound (a search's best so far),
  // it stops as soon as the sum shows the cost will exceed it (the terms are >= 0), and returns
  // infinity then: the search picks the same best, and most candidates far from it cost a
  // fraction of the points. (The margin keeps the rounding of the mean out of the choice.)
  const auto evaluate = [&](double yaw, const Eigen::Vector2d& shift,
                            double bound = std::numeric_limits<double>::infinity()) {
    const Eigen::Isometry3d b_from_a =
        (correction_of(yaw, shift, pivot) * world_from_b).inverse() * world_from_a;
    const Eigen::Matrix3d r = b_from_a.linear();
    const Eigen::Vector3d t = b_from_a.translation();
    const double prior = s.shift_prior * shift.squaredNorm() / (s.shift_sigma * s.shift_sigma);
    const double stop = (bound - prior) * static_cast<double>(a.size()) * (1 + 1e-9);
    Evaluation e;
    double sum = 0;
    for (const Eigen::Vector3d& p : a) {
      if (sum > stop) {
        e.cost = std::numeric_limits<double>::infinity();
        return e;
      }
      const Eigen::Vector3d q = r * p + t;
      if (q.z() < 0.05) {
        sum += tau;
        continue;
      }
      const double u = camera.fx * q.x() / q.z() + camera.cx;
      const double v = camera.fy * q.y() / q.z() + camera.cy;
      if (!(u >= 0 && u < umax && v >= 0 && v < vmax)) {
        sum += tau;
        continue;
      }
      ++e.inside;
      const float measured = disparity_at(disparity_b, u, v);
      const float predicted = static_cast<float>(fb / q.z());
      sum += std::isnan(measured) ? tau : std::min(std::abs(predicted - measured), tau);
    }
    e.cost = sum / static_cast<double>(a.size()) + prior;
    return e;
  };

  // The best on a coarse grid of turns and shifts, then the turn and the shift by turns on fine
  // steps around it. A candidate met before (the fine searches overlap, and clamping at the
  // range's edge repeats one) is not evaluated again: it cost no less than the best then, and
  // the best only falls, so it cannot win now.
  double best_yaw = 0;
  Eigen::Vector2d best_shift = Eigen::Vector2d::Zero();
  double best_cost = evaluate(0, best_shift).cost;
  std::vector<std::array<double, 3>> met{{0.0, 0.0, 0.0}};
  const auto improves = [&](double yaw, const Eigen::Vector2d& shift) {
    const std::array<double, 3> key{yaw, shift.x(), shift.y()};
    if (std::find(met.begin(), met.end(), key) != met.end()) return false;
    met.push_back(key);
    const double c = evaluate(yaw, shift, best_cost).cost;
    if (!(c < best_cost)) return false;
    best_cost = c;
    return true;
  };
  const auto search_yaw = [&](double step, int steps_either_side) {
    const double centre = best_yaw;
    for (int i = -steps_either_side; i <= steps_either_side; ++i) {
      const double yaw = std::clamp(centre + i * step, -s.max_yaw, s.max_yaw);
      if (improves(yaw, best_shift)) best_yaw = yaw;
    }
  };
  const auto search_shift = [&](double step, int steps_either_side) {
    const Eigen::Vector2d centre = best_shift;
    for (int iy = -steps_either_side; iy <= steps_either_side; ++iy)
      for (int ix = -steps_either_side; ix <= steps_either_side; ++ix) {
        const Eigen::Vector2d shift =
            (centre + step * Eigen::Vector2d(ix, iy)).cwiseMax(-s.max_shift).cwiseMin(s.max_shift);
        if (improves(best_yaw, shift)) best_shift = shift;
      }
  };
  const double coarse_shift = s.coarse_shift_step;
  // The turn and the sideways shift both move the image sideways: on the coarse grid the two
  // are searched together (one after the other, a shift not yet found turns the best turn by
  // as much as the slip itself).
  {
    const int yaws = static_cast<int>(std::floor(s.max_yaw / s.coarse_yaw_step));
    const int shifts = static_cast<int>(std::floor(s.max_shift / coarse_shift));
    for (int i = -yaws; i <= yaws; ++i)
      for (int iy = -shifts; iy <= shifts; ++iy)
        for (int ix = -shifts; ix <= shifts; ++ix) {
          const double yaw = i * s.coarse_yaw_step;
          const Eigen::Vector2d shift = coarse_shift * Eigen::Vector2d(ix, iy);
          if (improves(yaw, shift)) best_yaw = yaw, best_shift = shift;
        }
  }
  const int fine_yaw = static_cast<int>(std::ceil(s.coarse_yaw_step / s.fine_yaw_step));
  const int fine_shift = static_cast<int>(std::ceil(coarse_shift / s.fine_shift_step));
  for (int round = 0; round < 2; ++round) {
    search_yaw(s.fine_yaw_step, fine_yaw);
    search_shift(s.fine_shift_step, fine_shift);
  }
  search_yaw(s.fine_yaw_step, fine_yaw);
  // Between the fine steps: the parabola through the best and its two neighbours.
  {
    const double step = s.fine_yaw_step;
    const double cm = evaluate(best_yaw - step, best_shift).cost;
    const double cp = evaluate(best_yaw + step, best_shift).cost;
    const double curvature = cm + cp - 2 * best_cost;
    if (curvature > 0) {
      const double offset = std::clamp(0.5 * (cm - cp) / curvature, -0.5, 0.5) * step;
      best_yaw = std::clamp(best_yaw + offset, -s.max_yaw, s.max_yaw);
    }
  }
  const Evaluation best = evaluate(best_yaw, best_shift);
  out.yaw = best_yaw;
  out.shift = best_shift;
  out.cost = best.cost;
  out.points = best.inside;
  out.peak = 0.5 * (evaluate(best_yaw - s.peak_probe, best_shift).cost +
                    evaluate(best_yaw + s.peak_probe, best_shift).cost) -
             best.cost;
  // A best on the searched range's edge is no measurement: the truth may lie beyond it.
  const bool interior = std::abs(best_yaw) < s.max_yaw - s.fine_yaw_step;
  out.accepted = interior && out.points >= s.min_points && out.peak >= s.min_peak;
  return out;
}

}  // namespace

ViewRegistration register_views(const Plane<float>& disparity_a,
                                const Eigen::Isometry3d& world_from_a,
                                const Plane<float>& disparity_b,
                                const Eigen::Isometry3d& world_from_b,
                                const geometry::StereoCamera& camera, const Eigen::Vector2d& pivot,
                                const ViewRegistrationSettings& s) {
  for (const Plane<float>* d : {&disparity_a, &disparity_b})
    if (d->width() != camera.image_width || d->height() != camera.image_height)
      throw std::invalid_argument(std::string("register_views: frame ") +
                                  (d == &disparity_a ? "A" : "B") +
                                  "'s disparity is not the camera's size");
  if (!(s.max_yaw >= 0) || !(s.max_shift >= 0) || !(s.coarse_yaw_step > 0) ||
      !(s.fine_yaw_step > 0) || !(s.fine_shift_step > 0) || !(s.coarse_shift_step > 0) ||
      !(s.truncation > 0) || s.max_points < 1 || !(s.peak_probe > 0) || !(s.edge_jump > 0) ||
      s.edge_reach < 1 || !(s.shift_sigma > 0) || !(s.shift_prior >= 0))
    throw std::invalid_argument(
        "register_views: steps, truncation, max_points, peak_probe and shift_sigma must be "
        "positive, the searched ranges and shift_prior >= 0");

  const ViewRegistration forward =
      one_way(disparity_a, world_from_a, disparity_b, world_from_b, camera, pivot, s);
  if (!s.both_ways) return forward;
  // B's points against A's disparity: the correction of A's pose, the inverse of B's. The two
  // err differently where the views differ (what either sees that the other does not): their
  // mean is the measurement, their disagreement a check on it.
  const ViewRegistration backward =
      one_way(disparity_b, world_from_b, disparity_a, world_from_a, camera, pivot, s);
  ViewRegistration out = forward;
  out.yaw = 0.5 * (forward.yaw - backward.yaw);
  out.shift = 0.5 * (forward.shift - backward.shift);
  out.points = std::min(forward.points, backward.points);
  out.cost = 0.5 * (forward.cost + backward.cost);
  out.peak = std::min(forward.peak, backward.peak);
  out.disagreement = std::abs(forward.yaw + backward.yaw);
  out.accepted = forward.accepted && backward.accepted && out.disagreement <= s.max_disagreement;
  return out;
}

}  // namespace stereowalk::perception
