#pragma once
// An independent model of the rendered stereo camera, for its tests. It is built from the conventions that
// camera/stereo_camera.hpp documents (world x forward, y left, z up; the rig on the robot; camera X right,
// Y down, Z forward; pixel (x, y) covering [x, x + 1) x [y, y + 1)) and from plain geometry: points go world
// -> robot frame -> camera frame -> pixel, and an image point is classified by casting its ray into the scene
// and taking the nearest surface. Nothing here is shaped like the renderer (no homographies, no image-space
// conics, no row intervals), so the two can only agree where both are right.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "camera/stereo_camera.hpp"

namespace diffbot::sim::oracle {

/// One camera of the rig at a robot pose [x, y, theta].
class Pinhole {
 public:
  Pinhole(const StereoCameraConfig& c, const Eigen::Vector3d& pose, Eye eye)
      : f_(c.focal_px),
        cx_(c.cx),
        cy_(c.cy),
        x_(pose(0)),
        y_(pose(1)),
        cos_(std::cos(pose(2))),
        sin_(std::sin(pose(2))),
        // The optical centre in the robot frame (forward, left, up): the left eye half a baseline to the
        // left of the rig centre, the right eye half a baseline to its right.
        eye_(c.mount_forward, c.mount_left + (eye == Eye::kLeft ? 0.5 : -0.5) * c.baseline, c.mount_height),
        centre_(Eigen::Vector3d(x_, y_, 0.0) + robot_to_world(eye_)) {}

  /// Camera coordinates (X right, Y down, Z forward) of a world point.
  [[nodiscard]] Eigen::Vector3d to_camera(const Eigen::Vector3d& w) const {
    // Into the robot frame: move to the robot, then undo its heading.
    const double dx = w.x() - x_, dy = w.y() - y_;
    const double forward = cos_ * dx + sin_ * dy, left = -sin_ * dx + cos_ * dy, up = w.z();
    // The optical axis is the robot's heading, horizontal; right is -left and down is -up.
    return {-(left - eye_.y()), -(up - eye_.z()), forward - eye_.x()};
  }

  /// u = cx + f X / Z, v = cy + f Y / Z; nullopt at or behind the camera.
  [[nodiscard]] std::optional<Eigen::Vector2d> pixel(const Eigen::Vector3d& w) const {
    const Eigen::Vector3d p = to_camera(w);
    if (!(p.z() > 0.0)) return std::nullopt;
    return Eigen::Vector2d(cx_ + f_ * p.x() / p.z(), cy_ + f_ * p.y() / p.z());
  }

  /// World position of the optical centre.
  [[nodiscard]] const Eigen::Vector3d& centre() const { return centre_; }

  /// World direction of the ray through image point (u, v), scaled to unit depth.
  [[nodiscard]] Eigen::Vector3d ray(double u, double v) const {
    const double X = (u - cx_) / f_, Y = (v - cy_) / f_;
    return robot_to_world(Eigen::Vector3d(1.0, -X, -Y));
  }

  [[nodiscard]] double focal() const { return f_; }

 private:
  [[nodiscard]] Eigen::Vector3d robot_to_world(const Eigen::Vector3d& r) const {
    return {cos_ * r.x() - sin_ * r.y(), sin_ * r.x() + cos_ * r.y(), r.z()};
  }

  double f_, cx_, cy_, x_, y_, cos_, sin_;
  Eigen::Vector3d eye_, centre_;
};

/// A vertical rectangle: centre, front normal (horizontal) and in-plane horizontal axis.
struct Rectangle {
  Eigen::Vector3d centre, normal, right;
  double half_width = 0.0, half_height = 0.0;
};

/// Facing angle -> front normal, and the right-hand direction of someone looking at the front (along
/// -normal): the normal turned a quarter turn counter-clockwise seen from above.
inline Eigen::Vector3d front_normal(double facing) { return {std::cos(facing), std::sin(facing), 0.0}; }
inline Eigen::Vector3d viewer_right(double facing) { return {-std::sin(facing), std::cos(facing), 0.0}; }

/// The scene of a StereoCameraConfig, with the surface classes numbered as the camera documents: wall,
/// floor, board front, board back, the circles, the occluders.
class Scene {
 public:
  static constexpr int kWall = 0, kFloor = 1, kFront = 2, kBack = 3, kFirstCircle = 4;

  explicit Scene(const StereoCameraConfig& c) : config_(c) {
    const PlanarTarget& t = c.target;
    board_ = {Eigen::Vector3d(t.position.x(), t.position.y(), t.centre_height), front_normal(t.facing),
              viewer_right(t.facing), 0.5 * t.width, 0.5 * t.height};
    for (const Occluder& o : c.occluders) {
      occluders_.push_back({Eigen::Vector3d(o.position.x(), o.position.y(), 0.5 * (o.z_min + o.z_max)),
                            front_normal(o.facing), viewer_right(o.facing), 0.5 * o.width,
                            0.5 * (o.z_max - o.z_min)});
    }
    const auto rgb = [](Rgb8 k) { return Eigen::Vector3d(k.r, k.g, k.b); };
    // The board is one colour on both sides; circles are only on its front.
    colours_ = {rgb(c.wall), rgb(c.floor), rgb(t.colour), rgb(t.colour)};
    for (const TargetCircle& k : t.circles) colours_.push_back(rgb(k.colour));
    for (const Occluder& o : c.occluders) colours_.push_back(rgb(o.colour));
  }

  [[nodiscard]] std::size_t circle_count() const { return config_.target.circles.size(); }
  [[nodiscard]] int circle_class(std::size_t i) const { return kFirstCircle + static_cast<int>(i); }
  [[nodiscard]] int occluder_class(std::size_t k) const {
    return kFirstCircle + static_cast<int>(circle_count() + k);
  }
  [[nodiscard]] bool is_circle(int cls) const {
    return cls >= kFirstCircle && cls < kFirstCircle + static_cast<int>(circle_count());
  }
  [[nodiscard]] const Eigen::Vector3d& colour(int cls) const {
    return colours_[static_cast<std::size_t>(cls)];
  }
  [[nodiscard]] std::size_t class_count() const { return colours_.size(); }

  /// World position of a point (a, b) of the board: a to the viewer's right, b up, from the board centre.
  [[nodiscard]] Eigen::Vector3d board_point(double a, double b) const {
    return board_.centre + a * board_.right + b * Eigen::Vector3d::UnitZ();
  }
  [[nodiscard]] Eigen::Vector3d circle_centre(std::size_t i) const {
    const TargetCircle& k = config_.target.circles[i];
    return board_point(k.u, k.v);
  }
  /// Whether a point lies on the side of the board its front faces.
  [[nodiscard]] bool in_front_of_board(const Eigen::Vector3d& p) const {
    return board_.normal.dot(p - board_.centre) > 0.0;
  }

  /// The surface seen through image point (u, v).
  [[nodiscard]] int classify(const Pinhole& cam, double u, double v) const {
    const Eigen::Vector3d o = cam.centre(), d = cam.ray(u, v);
    double best = std::numeric_limits<double>::infinity();
    int cls = kWall;  // nothing hit: the wall at infinity
    if (d.z() < 0.0) {
      best = -o.z() / d.z();
      cls = kFloor;
    }
    double a = 0.0, b = 0.0;
    if (hit(board_, o, d, best, a, b)) cls = in_front_of_board(o) ? kFront : kBack;
    bool board_nearest = cls == kFront;
    for (std::size_t k = 0; k < occluders_.size(); ++k) {
      double oa = 0.0, ob = 0.0;
      if (hit(occluders_[k], o, d, best, oa, ob)) {
        cls = occluder_class(k);
        board_nearest = false;
      }
    }
    if (board_nearest) {
      const auto& circles = config_.target.circles;
      for (std::size_t i = 0; i < circles.size(); ++i) {
        const double du = a - circles[i].u, dv = b - circles[i].v;
        if (du * du + dv * dv <= circles[i].radius * circles[i].radius) return circle_class(i);
      }
    }
    return cls;
  }

  /// classify(), or -1 when a point eps away (in any diagonal direction) sees another surface: a point that
  /// close to an edge may be decided either way by rounding.
  [[nodiscard]] int robust_class(const Pinhole& cam, double u, double v, double eps = 1e-6) const {
    const int c = classify(cam, u, v);
    for (double du : {-eps, eps}) {
      for (double dv : {-eps, eps}) {
        if (classify(cam, u + du, v + dv) != c) return -1;
      }
    }
    return c;
  }

  /// Where image row v crosses circle i, as [u_lo, u_hi]; nullopt when it does not (or the camera sees the
  /// board's back, or the chord reaches behind the camera). The row's rays fill a plane through the optical
  /// centre; on the board that plane is a line, and the line cuts the circle in a chord whose end points
  /// project to the ends of the span. Ignores occluders and the floor.
  [[nodiscard]] std::optional<std::pair<double, double>> circle_span(const Pinhole& cam, std::size_t i,
                                                                     double v) const {
    if (!in_front_of_board(cam.centre())) return std::nullopt;
    const TargetCircle& k = config_.target.circles[i];
    const Eigen::Vector3d centre = circle_centre(i);
    // Row v holds the points with Y = k Z in camera coordinates, k = (v - cy) / f; phi = Y - k Z is affine
    // in the board coordinates (a, b) around the circle centre.
    const double slope = (v - config_.cy) / config_.focal_px;
    const auto phi = [&](const Eigen::Vector3d& w) {
      const Eigen::Vector3d p = cam.to_camera(w);
      return p.y() - slope * p.z();
    };
    const double p0 = phi(centre);
    const double pa = phi(centre + board_.right) - p0, pb = phi(centre + Eigen::Vector3d::UnitZ()) - p0;
    const double norm = std::hypot(pa, pb);
    if (!(norm > 0.0)) return std::nullopt;
    const double dist = -p0 / norm;  // signed distance of the line from the circle centre, along (pa, pb)
    if (std::abs(dist) >= k.radius) return std::nullopt;
    const double half = std::sqrt(k.radius * k.radius - dist * dist);
    const Eigen::Vector2d foot = dist * Eigen::Vector2d(pa, pb) / norm, along(-pb / norm, pa / norm);
    const auto end = [&](double s) {
      const Eigen::Vector2d e = foot + s * half * along;
      return cam.pixel(centre + e.x() * board_.right + e.y() * Eigen::Vector3d::UnitZ());
    };
    const auto e0 = end(-1.0), e1 = end(1.0);
    if (!e0 || !e1) return std::nullopt;
    return std::make_pair(std::min(e0->x(), e1->x()), std::max(e0->x(), e1->x()));
  }

  /// Area fraction of pixel (x, y) inside circle i with the camera's documented rule: exact along each of n
  /// sub-rows at v = y + (j + 1/2) / n, averaged.
  [[nodiscard]] double circle_coverage(const Pinhole& cam, std::size_t i, int x, int y, int n) const {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      const auto s = circle_span(cam, i, y + (j + 0.5) / n);
      if (s) sum += std::max(0.0, std::min(x + 1.0, s->second) - std::max(static_cast<double>(x), s->first));
    }
    return sum / n;
  }

 private:
  /// Ray o + t d meets rectangle r at 0 < t < best: updates best and the in-plane coordinates.
  static bool hit(const Rectangle& r, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& best,
                  double& a, double& b) {
    const double den = r.normal.dot(d);
    if (den == 0.0) return false;
    const double t = r.normal.dot(r.centre - o) / den;
    if (!(t > 0.0) || t >= best) return false;
    const Eigen::Vector3d q = o + t * d - r.centre;
    const double qa = q.dot(r.right), qb = q.z();
    if (std::abs(qa) > r.half_width || std::abs(qb) > r.half_height) return false;
    best = t;
    a = qa;
    b = qb;
    return true;
  }

  StereoCameraConfig config_;
  Rectangle board_;
  std::vector<Rectangle> occluders_;
  std::vector<Eigen::Vector3d> colours_;
};

/// Gain of image column x: the nominal gain at the image centre, changing linearly by gain_gradient (as a
/// fraction of it) from the left image edge to the right one, taken at the pixel centre.
inline double column_gain(const StereoCameraConfig& c, int x) {
  return c.gain * (1.0 + c.gain_gradient * ((x + 0.5) / c.width - 0.5));
}

/// What the oracle expects of one pixel of a clean image (before the gain).
struct PixelExpectation {
  enum Kind : std::uint8_t {
    kValue,      ///< exactly `value` up to the final rounding
    kBetween,    ///< each channel within [lo, hi]: a mix of the surfaces around the pixel
    kAmbiguous,  ///< a sample lies on an edge (rounding decides it): not checked
  };
  Kind kind = kValue;
  bool circle = false;  ///< touched by a circle (its value from the circle's coverage)
  Eigen::Vector3d value = Eigen::Vector3d::Zero(), lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
};

/// Visits the expectation for every pixel of one clean image, from the documented image formation:
///   - a pixel touched by one circle and otherwise on the board front (no occluder in the scene, no other
///     circle): the circle's coverage by n = supersampling exact sub-rows, mixing circle and board colours;
///   - a pixel with no circle in or next to it: the mean of its 4 x 4 samples at the cell centres (pure
///     surfaces give their colour; board outlines and the horizon a 4 x 4 supersampled mix);
///   - anything else (circles next to occluders or to another surface): only bounded by the colours of the
///     surfaces seen in and around it.
/// "Around" is the 3 x 3 block of pixels, sampled at 2 x 2 points per pixel: a straight edge that reaches
/// into the pixel leaves a disc of radius 1/2 px of the far side inside the block, and such a disc always
/// holds a point of that half-pixel lattice. So the scene's surfaces must be at least 1/2 px across.
/// Scenes of up to 64 surfaces. visit(x, y, expectation).
template <typename Visit>
void for_each_expected_pixel(const StereoCameraConfig& c, const Scene& scene, const Pinhole& cam,
                             Visit&& visit) {
  if (scene.class_count() > 64) throw std::invalid_argument("oracle: more than 64 surfaces");
  const int W = c.width, H = c.height, n = c.supersampling;
  const auto w = static_cast<std::size_t>(W);
  const auto bit = [](int cls) { return std::uint64_t{1} << cls; };
  std::uint64_t circle_bits = 0;
  for (std::size_t i = 0; i < scene.circle_count(); ++i) circle_bits |= bit(scene.circle_class(i));
  const std::uint64_t front = bit(Scene::kFront);

  // Three rows in a ring: per pixel the surfaces its 2 x 2 samples see and the circles touching it (as
  // bits, also OR-ed over the pixel and its left and right neighbours), and its circle coverage by the
  // exact sub-row rule (used only where one circle touches).
  std::vector<std::uint64_t> seen_rows(3 * w), near_seen(3 * w), touching_rows(3 * w), near_touching(3 * w);
  std::vector<double> coverage_rows(3 * w);
  const auto fill_row = [&](int y) {
    const std::size_t o = static_cast<std::size_t>(y % 3) * w;
    std::uint64_t* seen = &seen_rows[o];
    std::uint64_t* touching = &touching_rows[o];
    double* coverage = &coverage_rows[o];
    for (int x = 0; x < W; ++x) {
      seen[x] = 0;
      for (double v : {y + 0.25, y + 0.75}) {
        seen[x] |= bit(scene.classify(cam, x + 0.25, v)) | bit(scene.classify(cam, x + 0.75, v));
      }
      touching[x] = 0;
      coverage[x] = 0.0;
    }
    for (std::size_t i = 0; i < scene.circle_count(); ++i) {
      for (int j = 0; j < n; ++j) {
        const auto s = scene.circle_span(cam, i, y + (j + 0.5) / n);
        if (!s) continue;
        const int x0 = std::max(0, static_cast<int>(std::floor(s->first)));
        const int x1 = std::min(W - 1, static_cast<int>(std::floor(s->second)));
        for (int x = x0; x <= x1; ++x) {
          const double len = std::min(x + 1.0, s->second) - std::max(static_cast<double>(x), s->first);
          if (!(len > 0.0)) continue;
          touching[x] |= bit(scene.circle_class(i));
          coverage[x] += len / n;
        }
      }
    }
    for (int x = 0; x < W; ++x) {
      const int l = std::max(0, x - 1), r = std::min(W - 1, x + 1);
      near_seen[o + static_cast<std::size_t>(x)] = seen[l] | seen[x] | seen[r];
      near_touching[o + static_cast<std::size_t>(x)] = touching[l] | touching[x] | touching[r];
    }
  };

  fill_row(0);
  for (int y = 0; y < H; ++y) {
    if (y + 1 < H) fill_row(y + 1);
    const std::size_t above = static_cast<std::size_t>(std::max(0, y - 1) % 3) * w,
                      here = static_cast<std::size_t>(y % 3) * w,
                      below = static_cast<std::size_t>(std::min(H - 1, y + 1) % 3) * w;
    for (int x = 0; x < W; ++x) {
      const auto k = static_cast<std::size_t>(x);
      PixelExpectation e;
      e.circle = touching_rows[here + k] != 0;
      // Over the 3 x 3 block of pixels around this one.
      const std::uint64_t seen = near_seen[above + k] | near_seen[here + k] | near_seen[below + k];
      const std::uint64_t circles = near_touching[above + k] | near_touching[here + k] |
                                    near_touching[below + k] | (seen & circle_bits);
      const bool one_circle = circles != 0 && (circles & (circles - 1)) == 0;
      if (one_circle && c.occluders.empty() && (seen & ~(front | circles)) == 0) {
        // One circle on the board front, nothing else about: its coverage mixes circle and board.
        int cc = 0;
        while ((circles >> cc & 1) == 0) ++cc;
        const double a = e.circle ? coverage_rows[here + k] : 0.0;
        e.value = a * scene.colour(cc) + (1.0 - a) * scene.colour(Scene::kFront);
      } else if (circles == 0 && (seen & (seen - 1)) == 0) {
        // One surface all about.
        int cls = 0;
        while ((seen >> cls & 1) == 0) ++cls;
        e.value = scene.colour(cls);
      } else if (circles == 0) {
        // The mean of the 4 x 4 samples, unless one is on an edge (then rounding decides it).
        for (int q = 0; q < 16; ++q) {
          const int cls = scene.robust_class(cam, x + (q % 4 + 0.5) / 4.0, y + (q / 4 + 0.5) / 4.0);
          if (cls < 0) {
            e.kind = PixelExpectation::kAmbiguous;
            break;
          }
          e.value += scene.colour(cls) / 16.0;
        }
      } else {
        // A circle with other surfaces about: between the colours of everything there (a circle's board too).
        e.kind = PixelExpectation::kBetween;
        const std::uint64_t there = seen | circles | front;
        e.lo = Eigen::Vector3d::Constant(255.0);
        for (int cls = 0; cls < static_cast<int>(scene.class_count()); ++cls) {
          if ((there >> cls & 1) == 0) continue;
          e.lo = e.lo.cwiseMin(scene.colour(cls));
          e.hi = e.hi.cwiseMax(scene.colour(cls));
        }
      }
      visit(x, y, e);
    }
  }
}

}  // namespace diffbot::sim::oracle
