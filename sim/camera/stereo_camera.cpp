#include "camera/stereo_camera.hpp"

#include "camera/lens_stage.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

namespace diffbot::sim {
namespace {

constexpr int kEdgeSamples = 4;  // per axis on pixels at edges between non-circle surfaces
constexpr std::size_t kNoiseTable = 1U << 16;
enum CircleSpanKind : std::uint8_t { kConstant, kInside, kOutside };

Eigen::Vector3d board_normal(double facing) { return {std::cos(facing), std::sin(facing), 0.0}; }
// Right-hand direction of someone facing the board's front (looking along -normal).
Eigen::Vector3d board_right(double facing) { return {-std::sin(facing), std::cos(facing), 0.0}; }

double affine(const Eigen::Vector3d& c, double u, double v) { return c(0) + c(1) * u + c(2) * v; }

// Residual tolerance of the board constraints on supersampled sub-rows, relative to the sum of the absolute
// terms: a million times the rounding error of classify(), which can therefore decide only inside it.
constexpr double kRobust = 1e-9;
constexpr int kRunPixels = 16;  // length of the per-class colour runs copied into uniform spans
// How far beyond the image the occluder parts' boxes are kept: past every point the image formation asks
// about (pixel corners and samples lie in [0, W] x [0, H]).
constexpr double kFrustumMargin = 2.0;
constexpr double kBoxMargin = 1e-6;  // of the occluder parts' images against rounding at their edges [px]

// Byte loops over whole rows: vectorised, and on x86-64 with GCC also built for AVX2 (picked at load time;
// integer code, so every variant gives the same bytes). The floating-point loops below have one build only.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define DIFFBOT_ROW_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define DIFFBOT_ROW_CLONES
#endif

// Level of each pixel of a row from its corner rows r0 (above) and r1: 0 uniform corners, 1 an edge, 2 an
// edge touching a circle. Returns whether any pixel is an edge.
DIFFBOT_ROW_CLONES bool edge_level_row(const std::uint8_t* r0, const std::uint8_t* r1, int W,
                                       std::uint8_t first_circle, std::uint8_t n_circles, std::uint8_t* out) {
  // Branch-free so that it vectorises; class - first_circle wraps around below the circles.
  const auto circle = [=](std::uint8_t c) {
    return static_cast<int>(static_cast<std::uint8_t>(c - first_circle) < n_circles);
  };
  for (int x = 0; x < W; ++x) {
    const std::uint8_t a = r0[x], b = r0[x + 1], c = r1[x], d = r1[x + 1];
    const bool edge = (a != b) | (a != c) | (a != d);
    const int touches_circle = circle(a) | circle(b) | circle(c) | circle(d);
    out[x] = static_cast<std::uint8_t>(edge ? 1 + touches_circle : 0);
  }
  std::uint8_t any = 0;
  for (int x = 0; x < W; ++x) any |= out[x];
  return any != 0;
}

// The roots of circle_span's quadratic on the n sub-rows of pixel row y, for every sub-row at once: the same
// operations as circle_span (so the same values where they are used), without its branches so that the loop
// vectorises. Writes B, C, the discriminant and the ordered roots per sub-row.
struct QuadraticRow {
  double dn0, dn2, bd, nu0, nu2, nv0, nv2, cu, cv, r2, p1, q1, A;
};
void quadratic_row(const QuadraticRow& f, int y, int n, double* __restrict B, double* __restrict C,
                   double* __restrict disc, double* __restrict lo, double* __restrict hi) {
  const double dn0 = f.dn0, dn2 = f.dn2, bd = f.bd, nu0 = f.nu0, nu2 = f.nu2, nv0 = f.nv0, nv2 = f.nv2;
  const double cu = f.cu, cv = f.cv, r2 = f.r2, p1 = f.p1, q1 = f.q1, A = f.A;
  for (int j = 0; j < n; ++j) {
    const double v = y + (j + 0.5) / n;
    const double ad = dn0 + dn2 * v;
    const double p0 = nu0 + nu2 * v - cu * ad, q0 = nv0 + nv2 * v - cv * ad;
    const double b = 2.0 * (p0 * p1 + q0 * q1 - r2 * ad * bd);
    const double c = p0 * p0 + q0 * q0 - r2 * ad * ad;
    const double d = b * b - 4.0 * A * c;
    const double q = -0.5 * (b + std::copysign(std::sqrt(d > 0.0 ? d : 0.0), b));
    const double r1 = q / A, r2b = c / q;
    B[j] = b;
    C[j] = c;
    disc[j] = d;
    lo[j] = r1 > r2b ? r2b : r1;
    hi[j] = r1 > r2b ? r1 : r2b;
  }
}

// Overlap of [x, x + 1] with [lo[j], hi[j]], or 1 minus it where outside[j] is 1, per sub-row, as
// span_length computes it.
void span_lengths(const double* __restrict lo, const double* __restrict hi, const double* __restrict outside,
                  int n, int x, double* __restrict length) {
  const double l = x, h = x + 1.0;
  for (int j = 0; j < n; ++j) {
    // std::max(0.0, std::min(h, hi[j]) - std::max(l, lo[j])), spelt out so that it vectorises.
    const double end = hi[j] < h ? hi[j] : h, start = l < lo[j] ? lo[j] : l, d = end - start;
    const double overlap = 0.0 < d ? d : 0.0;
    const double complement = 1.0 - overlap;
    length[j] = outside[j] != 0.0 ? complement : overlap;
  }
}

// The maximum over each 3 x 3 neighbourhood (clipped at the borders) of the rows above, here and below.
DIFFBOT_ROW_CLONES void dilate_row(const std::uint8_t* above, const std::uint8_t* here,
                                   const std::uint8_t* below, std::size_t W, std::uint8_t* vertical,
                                   std::uint8_t* out) {
  for (std::size_t x = 0; x < W; ++x) vertical[x] = std::max(std::max(above[x], here[x]), below[x]);
  if (W == 1) {
    out[0] = vertical[0];
    return;
  }
  out[0] = std::max(vertical[0], vertical[1]);
  for (std::size_t x = 1; x + 1 < W; ++x)
    out[x] = std::max(std::max(vertical[x - 1], vertical[x]), vertical[x + 1]);
  out[W - 1] = std::max(vertical[W - 2], vertical[W - 1]);
}
}  // namespace

std::vector<TargetCircle> default_target_circles() {
  const Rgb8 red = kTargetRed;
  return {{-0.50, 0.12, 0.07, red},
          {-0.25, -0.06, 0.07, red},
          {0.0, 0.0, 0.07, red},
          {0.25, 0.06, 0.07, red},
          {0.50, -0.12, 0.07, red}};
}

std::string StereoCameraConfig::validate() const {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192) return "image size must be 1..8192";
  if (!(focal_px > 0.0)) return "focal_px must be > 0";
  if (!(baseline > 0.0)) return "baseline must be > 0";
  if (!(cx >= 0.0 && cx <= width && cy >= 0.0 && cy <= height)) return "principal point outside the image";
  if (!(mount_height > 0.0)) return "mount_height must be > 0";
  if (supersampling < 1 || supersampling > 64) return "supersampling must be 1..64";
  if (!(gain > 0.0) || !std::isfinite(gain) || !std::isfinite(gain_gradient))
    return "gain must be finite and > 0";
  if (!(noise_std >= 0.0) || !std::isfinite(noise_std)) return "noise_std must be finite and >= 0";
  if (!(target.width > 0.0 && target.height > 0.0)) return "target size must be > 0";
  for (const TargetCircle& c : target.circles) {
    if (!(c.radius > 0.0) || std::abs(c.u) + c.radius > 0.5 * target.width ||
        std::abs(c.v) + c.radius > 0.5 * target.height) {
      return "every circle must have radius > 0 and lie on the board";
    }
  }
  for (const Occluder& o : occluders) {
    if (!(o.width > 0.0 && o.z_max > o.z_min)) return "occluders need width > 0 and z_max > z_min";
  }
  if (StereoCamera::kFirstCircle + target.circles.size() + occluders.size() > 255)
    return "too many circles and occluders";
  return {};
}

StereoCamera::StereoCamera(StereoCameraConfig config) : config_(std::move(config)) {
  const std::string err = config_.validate();
  if (!err.empty()) throw std::invalid_argument("stereo camera: " + err);
  const auto rgb = [](Rgb8 c) { return Eigen::Vector3f(c.r, c.g, c.b); };
  class_colour_ = {rgb(config_.wall), rgb(config_.floor), rgb(config_.target.colour),
                   rgb(config_.target.colour)};
  for (const TargetCircle& c : config_.target.circles) class_colour_.push_back(rgb(c.colour));
  for (const Occluder& o : config_.occluders) class_colour_.push_back(rgb(o.colour));
  for (const Eigen::Vector3f& c : class_colour_) {
    for (int k = 0; k < kRunPixels; ++k) class_run_.insert(class_run_.end(), {c(0), c(1), c(2)});
  }

  // The table holds noise_std * N(0, 1) samples: the product the noise of a sample is.
  const auto noise = static_cast<float>(config_.noise_std);
  noisy_ = noise > 0.0f;
  std::mt19937_64 gen(config_.seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  noise_table_.resize(kNoiseTable);
  for (float& x : noise_table_) x = noise * normal(gen);
  rng_state_ = config_.seed ^ 0x5851f42d4c957f2dULL;

  const int W = config_.width;
  channel_gain_.resize(3 * static_cast<std::size_t>(W));
  for (int x = 0; x < W; ++x) {
    const auto g = static_cast<float>(config_.gain * (1.0 + config_.gain_gradient * ((x + 0.5) / W - 0.5)));
    for (std::size_t k = 0; k < 3; ++k) channel_gain_[3 * static_cast<std::size_t>(x) + k] = g;
  }
  const PlanarTarget& t = config_.target;
  board_over_floor_ = !(t.centre_height - 0.5 * t.height < 0.0);
  circle_rows_.resize(t.circles.size());
  for (CircleRow& c : circle_rows_) {
    const auto n = static_cast<std::size_t>(config_.supersampling);
    c.lo.resize(n);
    c.hi.resize(n);
    c.length.resize(n);
    c.outside.resize(n);
  }
  simd_level_ = detail::best_simd_level();
  if (config_.lens.active()) lens_ = std::make_unique<LensStage>(config_);
}

StereoCamera::~StereoCamera() = default;
StereoCamera::StereoCamera(StereoCamera&&) noexcept = default;
StereoCamera& StereoCamera::operator=(StereoCamera&&) noexcept = default;

StereoCamera::View StereoCamera::make_view(const Eigen::Vector3d& pose, Eye eye) const {
  const double c = std::cos(pose(2)), s = std::sin(pose(2));
  const Eigen::Vector3d forward(c, s, 0.0), left(-s, c, 0.0);
  const Eigen::Vector3d rig = Eigen::Vector3d(pose(0), pose(1), 0.0) + config_.mount_forward * forward +
                              config_.mount_left * left + Eigen::Vector3d(0.0, 0.0, config_.mount_height);
  const double side = eye == Eye::kLeft ? 0.5 : -0.5;
  return {rig + side * config_.baseline * left, -left, Eigen::Vector3d(0.0, 0.0, -1.0), forward};
}

void StereoCamera::build_quads(const View& view) {
  view_height_ = view.centre.z();
  const double f = config_.focal_px;
  // d(u, v) = D0 + u Du + v Dv
  const Eigen::Vector3d Du = view.x_axis / f, Dv = view.y_axis / f;
  const Eigen::Vector3d D0 = view.z_axis - config_.cx * Du - config_.cy * Dv;
  const auto form = [&](const Eigen::Vector3d& a) {
    return Eigen::Vector3d(a.dot(D0), a.dot(Du), a.dot(Dv));
  };
  const auto make = [&](const Eigen::Vector3d& p0, double facing, double half_u, double half_v, int cls) {
    const Eigen::Vector3d n = board_normal(facing), eu = board_right(facing), ev(0.0, 0.0, 1.0);
    Quad q;
    q.k = n.dot(p0 - view.centre);
    q.dn = form(n);
    // p_u = ((C - P0).eu (n.d) + k (d.eu)) / (n.d), and the same for v.
    q.nu = (view.centre - p0).dot(eu) * q.dn + q.k * form(eu);
    q.nv = (view.centre - p0).dot(ev) * q.dn + q.k * form(ev);
    q.half_u = half_u;
    q.half_v = half_v;
    q.front = q.k < 0.0;
    q.cls = cls;
    return q;
  };
  const auto with_box = [](Quad q, const Box& b) {
    q.u_min = b.u_min;
    q.u_max = b.u_max;
    q.v_min = b.v_min;
    q.v_max = b.v_max;
    return q;
  };
  const PlanarTarget& t = config_.target;
  const Eigen::Vector3d board_centre(t.position.x(), t.position.y(), t.centre_height);
  quads_.clear();
  Quad board = make(board_centre, t.facing, 0.5 * t.width, 0.5 * t.height, 0);
  board.cls = board.front ? kBoardFront : kBoardBack;
  quads_.push_back(with_box(board, rect_box(view, board_centre, t.facing, 0.5 * t.width, 0.5 * t.height)));
  int cls = kFirstCircle + static_cast<int>(t.circles.size());
  // The board's plane splits each occluder: what lies beyond it cannot be in front of the board, so only the
  // near part can hide a pixel the board fills. The camera's side is where side * n.(P - centre) + |k| >= 0.
  const Eigen::Vector3d bn = board_normal(t.facing);
  const double side = board.k < 0.0 ? 1.0 : -1.0, bk = std::abs(board.k);
  for (const Occluder& o : config_.occluders) {
    const Eigen::Vector3d c(o.position.x(), o.position.y(), 0.5 * (o.z_min + o.z_max));
    const double hu = 0.5 * o.width, hv = 0.5 * (o.z_max - o.z_min);
    Quad q = with_box(make(c, o.facing, hu, hv, cls++), rect_box(view, c, o.facing, hu, hv));
    const Eigen::Vector3d eu = board_right(o.facing), ev(0.0, 0.0, 1.0);
    const Eigen::Vector3d corners[4] = {c - hu * eu - hv * ev, c + hu * eu - hv * ev, c + hu * eu + hv * ev,
                                        c - hu * eu + hv * ev};
    if (board.k == 0.0) {
      // The camera in the board's plane sees no board: all of the occluder counts as near.
      q.near_image = clip_to_view(view, corners, 4, Eigen::Vector3d::Zero(), 1.0);
      q.far = clip_to_view(view, corners, 4, Eigen::Vector3d::Zero(), -1.0).box();
    } else {
      // The slab both parts share leaves classify()'s depth comparison only points well beyond the plane.
      double scale = 0.0;
      for (const Eigen::Vector3d& p : corners) scale = std::max(scale, (p - view.centre).norm());
      const double tol = 1e-9 * (1.0 + bk + scale);
      q.near_image = clip_to_view(view, corners, 4, side * bn, bk + tol);
      q.far = clip_to_view(view, corners, 4, -side * bn, tol - bk).box();
    }
    q.near = q.near_image.box();
    quads_.push_back(q);
  }
  build_circles(view, board_centre);
}

void StereoCamera::build_circles(const View& view, const Eigen::Vector3d& board_centre) {
  const PlanarTarget& t = config_.target;
  circle_forms_.clear();
  const Quad& front = quads_.front();
  for (const TargetCircle& c : t.circles) {
    const double r2 = c.radius * c.radius, bd = front.dn(1);
    CircleForm cf;
    cf.p1 = front.nu(1) - c.u * bd;
    cf.q1 = front.nv(1) - c.v * bd;
    cf.A = cf.p1 * cf.p1 + cf.q1 * cf.q1 - r2 * bd * bd;
    circle_forms_.push_back(cf);
  }
  circle_boxes_.clear();
  const Eigen::Vector3d eu = board_right(t.facing), ev(0.0, 0.0, 1.0);
  for (const TargetCircle& c : t.circles) {
    circle_boxes_.push_back(rect_box(view, board_centre + c.u * eu + c.v * ev, t.facing, c.radius, c.radius));
  }
}

StereoCamera::Box StereoCamera::rect_box(const View& view, const Eigen::Vector3d& p0, double facing,
                                         double hu, double hv) const {
  const Eigen::Vector3d eu = board_right(facing), ev(0.0, 0.0, 1.0);
  const Eigen::Vector3d c[4] = {p0 - hu * eu - hv * ev, p0 + hu * eu - hv * ev, p0 - hu * eu + hv * ev,
                                p0 + hu * eu + hv * ev};
  return image_box(view, c, 4);
}

StereoCamera::Box StereoCamera::image_box(const View& view, const Eigen::Vector3d* points, int n) const {
  Box b{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = points[i] - view.centre;
    const double Z = d.dot(view.z_axis);
    if (!(Z > 1e-6)) {
      // Part of it is behind the camera: no useful box.
      return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
              -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    }
    const double u = config_.cx + config_.focal_px * d.dot(view.x_axis) / Z;
    const double v = config_.cy + config_.focal_px * d.dot(view.y_axis) / Z;
    b.u_min = std::min(b.u_min, u);
    b.u_max = std::max(b.u_max, u);
    b.v_min = std::min(b.v_min, v);
    b.v_max = std::max(b.v_max, v);
  }
  // A small margin against rounding at the box edges.
  b.u_min -= 1e-6;
  b.v_min -= 1e-6;
  b.u_max += 1e-6;
  b.v_max += 1e-6;
  return b;
}

StereoCamera::ImagePolygon StereoCamera::clip_to_view(const View& view, const Eigen::Vector3d* corners, int n,
                                                      const Eigen::Vector3d& h, double h0) const {
  constexpr int kMax = ImagePolygon::kMax;
  ImagePolygon out;
  if (n > 4) {
    out.everywhere = true;
    return out;
  }
  // In camera coordinates (X right, Y down, Z forward), each bound is a half-space a.P + a0 >= 0: the
  // given one, then the image widened by the margin (the planes through the optical centre and its edges,
  // which together keep Z >= 0).
  const double f = config_.focal_px, m = kFrustumMargin;
  const double W = config_.width, H = config_.height, cx = config_.cx, cy = config_.cy;
  const Eigen::Vector3d a[5] = {{h.dot(view.x_axis), h.dot(view.y_axis), h.dot(view.z_axis)},
                                {f, 0.0, cx + m},
                                {-f, 0.0, W + m - cx},
                                {0.0, f, cy + m},
                                {0.0, -f, H + m - cy}};
  const double a0[5] = {h0, 0.0, 0.0, 0.0, 0.0};
  Eigen::Vector3d poly[kMax], next[kMax];
  double scale = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = corners[i] - view.centre;
    poly[i] = {d.dot(view.x_axis), d.dot(view.y_axis), d.dot(view.z_axis)};
    scale = std::max(scale, poly[i].norm());
  }
  // Sutherland-Hodgman: keep the corners inside each bound and add the crossings of the edges.
  for (int k = 0; k < 5 && n > 0; ++k) {
    int kept = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d& p = poly[i];
      const Eigen::Vector3d& q = poly[(i + 1) % n];
      const double sp = a[k].dot(p) + a0[k], sq = a[k].dot(q) + a0[k];
      if (sp >= 0.0) next[kept++] = p;
      if ((sp >= 0.0) != (sq >= 0.0)) next[kept++] = p + (sp / (sp - sq)) * (q - p);
    }
    n = kept;
    std::copy(next, next + n, poly);
  }
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = poly[i];
    // A corner at the optical centre has no direction; near it, rounding would move its image too far.
    if (!(p.z() > 1e-6 * scale)) {
      out.everywhere = true;
      return out;
    }
    // Inside the widened image up to rounding: clamp to it.
    out.u[i] = std::clamp(cx + f * p.x() / p.z(), -m, W + m);
    out.v[i] = std::clamp(cy + f * p.y() / p.z(), -m, H + m);
  }
  out.n = n;
  return out;
}

StereoCamera::Box StereoCamera::ImagePolygon::box() const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (everywhere) return {-kInf, kInf, -kInf, kInf};
  Box b{kInf, -kInf, kInf, -kInf};
  for (int i = 0; i < n; ++i) {
    b.u_min = std::min(b.u_min, u[i] - kBoxMargin);
    b.u_max = std::max(b.u_max, u[i] + kBoxMargin);
    b.v_min = std::min(b.v_min, v[i] - kBoxMargin);
    b.v_max = std::max(b.v_max, v[i] + kBoxMargin);
  }
  return b;
}

std::pair<double, double> StereoCamera::ImagePolygon::strip(double y0, double y1) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (everywhere) return {-kInf, kInf};
  // The polygon is convex, so is its part in the strip: its corners are the polygon's corners in the strip
  // and the crossings of the polygon's edges with the strip's two lines.
  y0 -= kBoxMargin;
  y1 += kBoxMargin;
  double lo = kInf, hi = -kInf;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    if (v[i] >= y0 && v[i] <= y1) {
      lo = std::min(lo, u[i]);
      hi = std::max(hi, u[i]);
    }
    for (double t : {y0, y1}) {
      if ((v[i] < t && v[j] > t) || (v[i] > t && v[j] < t)) {
        const double x = u[i] + (t - v[i]) / (v[j] - v[i]) * (u[j] - u[i]);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
  }
  return {lo - kBoxMargin, hi + kBoxMargin};
}

int StereoCamera::classify(const View& view, double u, double v) const {
  double best = std::numeric_limits<double>::infinity();
  int cls = kWall;
  // The floor z = 0 below the horizon: d_z = -(v - cy) / f (the camera's Y axis points down).
  if (v > config_.cy) {
    best = view.centre.z() * config_.focal_px / (v - config_.cy);
    cls = kFloor;
  }
  double board_u = 0.0, board_v = 0.0;
  for (const Quad& q : quads_) {
    if (u < q.u_min || u > q.u_max || v < q.v_min || v > q.v_max) continue;
    const double den = affine(q.dn, u, v);
    if (den == 0.0) continue;
    const double inv = 1.0 / den;
    const double s = q.k * inv;
    if (!(s > 0.0) || s >= best) continue;
    const double pu = affine(q.nu, u, v) * inv;
    const double pv = affine(q.nv, u, v) * inv;
    if (std::abs(pu) > q.half_u || std::abs(pv) > q.half_v) continue;
    best = s;
    cls = q.cls;
    board_u = pu;
    board_v = pv;
  }
  if (cls == kBoardFront) {
    const auto& circles = config_.target.circles;
    for (std::size_t i = 0; i < circles.size(); ++i) {
      if (!circle_boxes_[i].contains(u, v)) continue;
      const double du = board_u - circles[i].u, dv = board_v - circles[i].v;
      if (du * du + dv * dv <= circles[i].radius * circles[i].radius)
        return kFirstCircle + static_cast<int>(i);
    }
  }
  return cls;
}

StereoCamera::CircleSpan StereoCamera::circle_span(int y, int j, std::size_t i, int n) const {
  const Quad& b = quads_.front();
  const TargetCircle& c = config_.target.circles[i];
  const double r2 = c.radius * c.radius;
  const double v = y + (j + 0.5) / n;
  // Along this row: Nu = au + bu u, Nv = av + bv u, n.d = ad + bd u; inside iff
  // (Nu - c_u n.d)^2 + (Nv - c_v n.d)^2 - r^2 (n.d)^2 <= 0, i.e. A u^2 + B u + C <= 0.
  const double ad = b.dn(0) + b.dn(2) * v, bd = b.dn(1);
  const double p0 = b.nu(0) + b.nu(2) * v - c.u * ad, p1 = b.nu(1) - c.u * bd;
  const double q0 = b.nv(0) + b.nv(2) * v - c.v * ad, q1 = b.nv(1) - c.v * bd;
  const double A = p1 * p1 + q1 * q1 - r2 * bd * bd;
  const double B = 2.0 * (p0 * p1 + q0 * q1 - r2 * ad * bd);
  const double C = p0 * p0 + q0 * q0 - r2 * ad * ad;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double scale = std::abs(A) + std::abs(B) + std::abs(C);
  if (std::abs(A) <= 1e-14 * scale) {
    // Linear: B u + C <= 0.
    if (B > 0.0) return {-kInf, -C / B, kInside};
    if (B < 0.0) return {-C / B, kInf, kInside};
    return {C <= 0.0 ? 1.0 : 0.0, 0.0, kConstant};
  }
  const double disc = B * B - 4.0 * A * C;
  if (disc <= 0.0) return {A < 0.0 ? 1.0 : 0.0, 0.0, kConstant};  // one sign everywhere
  // Numerically stable roots.
  const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
  double r1 = q / A, r2b = C / q;
  if (r1 > r2b) std::swap(r1, r2b);
  // A conic opening the other way (A < 0) is inside outside the roots.
  return {r1, r2b, A > 0.0 ? kInside : kOutside};
}

double StereoCamera::span_length(const CircleSpan& s, int x) {
  const double lo = x, hi = x + 1.0;
  const auto overlap = [&](double a0, double a1) {
    return std::max(0.0, std::min(hi, a1) - std::max(lo, a0));
  };
  switch (s.kind) {
    case kInside:
      return overlap(s.lo, s.hi);
    case kOutside:
      return 1.0 - overlap(s.lo, s.hi);
    default:
      return s.lo;
  }
}

double StereoCamera::circle_coverage(int x, int y, std::size_t i, int n) const {
  double covered = 0.0;
  for (int j = 0; j < n; ++j) covered += span_length(circle_span(y, j, i, n), x);
  return covered / n;
}

double StereoCamera::cached_circle_coverage(int x, int y, std::size_t i) {
  const int n = config_.supersampling;
  CircleRow& c = circle_rows_[i];
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (c.y != y) {
    // circle_span for every sub-row: the vectorised roots, then its branches.
    const Quad& b = quads_.front();
    const TargetCircle& tc = config_.target.circles[i];
    const CircleForm& f = circle_forms_[i];
    const QuadraticRow q{b.dn(0), b.dn(2), b.dn(1), b.nu(0), b.nu(2),
                         b.nv(0), b.nv(2), tc.u,    tc.v,    tc.radius * tc.radius,
                         f.p1,    f.q1,    f.A};
    double B[64], C[64], disc[64];
    quadratic_row(q, y, n, B, C, disc, c.lo.data(), c.hi.data());
    c.y = y;
    c.regular = true;
    c.full_lo = c.hull_hi = -kInf;
    c.full_hi = c.hull_lo = kInf;
    int inside = 0;
    const double A = f.A;
    for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
      const double scale = std::abs(A) + std::abs(B[j]) + std::abs(C[j]);
      double& lo = c.lo[j];
      double& hi = c.hi[j];
      c.outside[j] = 0.0;
      if (std::abs(A) <= 1e-14 * scale) {
        // Linear: B u + C <= 0. A constant fraction is an interval whose overlap is exactly 1 or 0.
        if (B[j] > 0.0) {
          lo = -kInf;
          hi = -C[j] / B[j];
        } else if (B[j] < 0.0) {
          lo = -C[j] / B[j];
          hi = kInf;
        } else {
          lo = C[j] <= 0.0 ? -kInf : kInf;
          hi = -lo;
        }
        c.regular = false;
      } else if (disc[j] <= 0.0) {
        lo = A < 0.0 ? -kInf : kInf;  // one sign everywhere
        hi = -lo;
        c.regular = c.regular && A > 0.0;
      } else if (A > 0.0) {
        ++inside;
        c.full_lo = std::max(c.full_lo, lo);
        c.full_hi = std::min(c.full_hi, hi);
        c.hull_lo = std::min(c.hull_lo, lo);
        c.hull_hi = std::max(c.hull_hi, hi);
      } else {
        c.outside[j] = 1.0;  // a conic opening the other way: inside outside the roots
        c.regular = false;
      }
    }
    if (inside < n) c.full_lo = kInf;  // an empty sub-row: never fully covered
  }
  // Pixels wholly inside or outside every span: each sub-row adds exactly (x + 1) - x = 1, or exactly 0.
  if (c.regular) {
    if (x >= c.full_lo && x + 1.0 <= c.full_hi) return 1.0;
    if (x + 1.0 <= c.hull_lo || x >= c.hull_hi) return 0.0;
  }
  span_lengths(c.lo.data(), c.hi.data(), c.outside.data(), n, x, c.length.data());
  double covered = 0.0;
  for (double l : c.length) covered += l;  // in sub-row order, as circle_coverage
  return covered / n;
}

double StereoCamera::exact_circle_coverage(const Eigen::Vector3d& pose, Eye eye, int x, int y, std::size_t i,
                                           int n) {
  build_quads(make_view(pose, eye));
  return circle_coverage(x, y, i, n);
}

double StereoCamera::sampled_circle_coverage(const Eigen::Vector3d& pose, Eye eye, int x, int y,
                                             std::size_t i, int n) {
  const View view = make_view(pose, eye);
  build_quads(view);
  int inside = 0;
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < n; ++k) {
      inside += classify(view, x + (k + 0.5) / n, y + (j + 0.5) / n) == kFirstCircle + static_cast<int>(i);
    }
  }
  return static_cast<double>(inside) / (n * n);
}

namespace {

// Shrinks [lo, hi] to the part where alpha + beta u <= 0.
void clip_half_line(double alpha, double beta, double& lo, double& hi) {
  if (beta > 0.0) {
    hi = std::min(hi, -alpha / beta);
  } else if (beta < 0.0) {
    lo = std::max(lo, -alpha / beta);
  } else if (alpha > 0.0) {
    lo = std::numeric_limits<double>::infinity();
  }
}

// Writes `cls` into row[x] for the integer x in [lo, hi] within [0, W].
void fill_interval(std::uint8_t* row, int W, double lo, double hi, int cls) {
  if (!(lo <= hi)) return;
  const int x0 = std::max(0, static_cast<int>(std::ceil(lo)));
  const int x1 = std::min(W, static_cast<int>(std::floor(hi)));
  for (int x = x0; x <= x1; ++x) row[x] = static_cast<std::uint8_t>(cls);
}

}  // namespace

void StereoCamera::classify_by_segments(const View& view, double v, int x0, int x1, std::uint8_t* row) {
  build_segments(row_segments_, v);
  const Segments& s = row_segments_;
  // Gap by gap: one classify() for the corners of a gap, one each for the corners inside a band.
  int x = x0;
  for (std::size_t g = 0; g <= s.lo.size() && x <= x1; ++g) {
    const double gap_end = g < s.lo.size() ? s.lo[g] : std::numeric_limits<double>::infinity();
    const int first = x;
    while (x <= x1 && x < gap_end) ++x;
    if (x > first) std::fill(row + first, row + x, static_cast<std::uint8_t>(classify(view, first, v)));
    for (; g < s.lo.size() && x <= x1 && x <= s.hi[g]; ++x)
      row[x] = static_cast<std::uint8_t>(classify(view, x, v));
  }
}

void StereoCamera::classify_row(const View& view, int y, std::uint8_t* row) {
  const int W = config_.width;
  const double v = y;
  std::fill(row, row + W + 1, static_cast<std::uint8_t>(v > config_.cy ? kFloor : kWall));
  const PlanarTarget& t = config_.target;
  const Quad& b = quads_.front();
  // Along the row: n.d = ad + bd u, N_u = au + bu u, N_v = av + bv u. The hit is in front of the camera
  // where k (n.d) > 0; there n.d has the sign of k, and |N / (n.d)| <= half becomes two linear inequalities.
  const double ad = b.dn(0) + b.dn(2) * v, bd = b.dn(1);
  const double au = b.nu(0) + b.nu(2) * v, bu = b.nu(1);
  const double av = b.nv(0) + b.nv(2) * v, bv = b.nv(1);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;  // the corners on the board: none yet
  if (!(v < b.v_min || v > b.v_max || b.k == 0.0)) {
    const double sg = b.k > 0.0 ? 1.0 : -1.0;
    lo = -1.0;
    hi = W + 1.0;
    clip_half_line(-b.k * ad, -b.k * bd, lo, hi);
    clip_half_line(sg * (au - b.half_u * ad), sg * (bu - b.half_u * bd), lo, hi);
    clip_half_line(-sg * (au + b.half_u * ad), -sg * (bu + b.half_u * bd), lo, hi);
    clip_half_line(sg * (av - b.half_v * ad), sg * (bv - b.half_v * bd), lo, hi);
    clip_half_line(-sg * (av + b.half_v * ad), -sg * (bv + b.half_v * bd), lo, hi);
  }
  // General path where an occluder may be seen on the row, or where the board reaches below the floor (then
  // the floor can hide part of it). An occluder part beyond the board's plane is hidden at the corners on the
  // board, so it needs the general path only where its box reaches past them.
  bool general = !board_over_floor_;
  double lo_box = std::numeric_limits<double>::infinity(), hi_box = -lo_box;
  for (std::size_t i = 0; i < quads_.size(); ++i) {
    const Quad& q = quads_[i];
    if (v < q.v_min || v > q.v_max) continue;
    lo_box = std::min(lo_box, q.u_min);
    hi_box = std::max(hi_box, q.u_max);
    if (i == 0) continue;
    if (!(v < q.near.v_min || v > q.near.v_max)) general = true;
    if (!(v < q.far.v_min || v > q.far.v_max) &&
        !(q.far.u_min > lo + kBoxMargin && q.far.u_max < hi - kBoxMargin))
      general = true;
  }
  if (general) {
    const int x0 = std::max(0, static_cast<int>(std::floor(std::max(lo_box, -1.0))));
    const int x1 = std::min(W, static_cast<int>(std::ceil(std::min(hi_box, W + 1.0))));
    classify_by_segments(view, v, x0, x1, row);
    return;
  }
  if (!(lo <= hi)) return;
  fill_interval(row, W, lo, hi, b.cls);
  if (b.cls != kBoardFront) return;
  // Circles, last first, so that the first circle wins where two overlap (as in classify).
  const auto& circles = t.circles;
  for (std::size_t k = circles.size(); k-- > 0;) {
    const Box& box = circle_boxes_[k];
    if (v < box.v_min || v > box.v_max) continue;
    const TargetCircle& c = circles[k];
    const double r2 = c.radius * c.radius;
    const double p0 = au - c.u * ad, p1 = bu - c.u * bd, q0 = av - c.v * ad, q1 = bv - c.v * bd;
    const double A = p1 * p1 + q1 * q1 - r2 * bd * bd;
    const double B = 2.0 * (p0 * p1 + q0 * q1 - r2 * ad * bd);
    const double C = p0 * p0 + q0 * q0 - r2 * ad * ad;
    const double disc = B * B - 4.0 * A * C;
    if (A > 0.0 && disc > 0.0) {
      const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
      const double r1 = q / A, r2b = C / q;
      fill_interval(row, W, std::max(lo, std::min(r1, r2b)), std::min(hi, std::max(r1, r2b)),
                    kFirstCircle + static_cast<int>(k));
    } else if (A <= 0.0) {
      // Not an ellipse in this view (the circle crosses the camera's vanishing line): point by point.
      const int x0 = std::max(0, static_cast<int>(std::floor(std::max(lo, box.u_min))));
      const int x1 = std::min(W, static_cast<int>(std::ceil(std::min(hi, box.u_max))));
      for (int x = x0; x <= x1; ++x) {
        const int cls = classify(view, x, v);
        if (cls == kFirstCircle + static_cast<int>(k)) row[x] = static_cast<std::uint8_t>(cls);
      }
    }
  }
}

namespace {

/// The bands of u along one row where a test of classify() is too close to its threshold to trust one
/// call for a whole segment.
struct Bands {
  std::vector<std::pair<double, double>>& raw;
  int W;
  bool whole = false;  ///< a test too close to its threshold along the entire row

  void band(double lo, double hi) {
    if (!(lo <= hi)) {
      whole = true;  // not finite
    } else if (hi >= -1.0 && lo <= W + 1.0) {
      raw.emplace_back(lo, hi);
    }
  }
  /// An exact comparison of u against t (a box edge).
  void split(double t) {
    if (std::isfinite(t)) band(t - 1e-9 * (1.0 + std::abs(t)), t + 1e-9 * (1.0 + std::abs(t)));
  }
  /// alpha + beta u, decided beyond tol (tol bounds rounding a million times over).
  void linear(double alpha, double beta, double tol) {
    if (beta == 0.0) {
      whole = whole || !(std::abs(alpha) > tol);
      return;
    }
    const double t = -alpha / beta, d = 2.0 * tol / std::abs(beta) + 1e-9 * (1.0 + std::abs(t));
    band(t - d, t + d);
  }
};

/// A plane's affine forms restricted to row v (value = a + b u) and their bounds over the row's u.
struct QuadRow {
  const void* quad;
  double k, ad, bd, au, bu, av, bv, sd, su, sv;
};

/// The circles' bands, where the board front (row r) is on the row: A u^2 + B u + C <= 0 as in
/// circle_span.
template <class Boxes>
void circle_bands(Bands& bands, const QuadRow& r, double v, const std::vector<TargetCircle>& circles,
                  const Boxes& boxes) {
  for (std::size_t i = 0; i < circles.size(); ++i) {
    const auto& box = boxes[i];
    if (v < box.v_min || v > box.v_max) continue;
    bands.split(box.u_min);
    bands.split(box.u_max);
    const TargetCircle& c = circles[i];
    const double r2 = c.radius * c.radius;
    const double p0 = r.au - c.u * r.ad, p1 = r.bu - c.u * r.bd, q0 = r.av - c.v * r.ad,
                 q1 = r.bv - c.v * r.bd;
    const double A = p1 * p1 + q1 * q1 - r2 * r.bd * r.bd;
    const double B = 2.0 * (p0 * p1 + q0 * q1 - r2 * r.ad * r.bd);
    const double C = p0 * p0 + q0 * q0 - r2 * r.ad * r.ad;
    const double pu = r.su + std::abs(c.u) * r.sd, pv = r.sv + std::abs(c.v) * r.sd;
    const double tol = kRobust * (pu * pu + pv * pv + r2 * r.sd * r.sd);
    const double disc = B * B - 4.0 * A * C;
    if (A == 0.0) {
      bands.linear(C, B, tol);
    } else if (disc > 0.0) {
      // |A (u - r1)(u - r2)| >= tol outside bands of 2 tol / sqrt(disc) around the roots.
      const double sq = std::sqrt(disc);
      const double q = -0.5 * (B + std::copysign(sq, B));
      for (double t : {q / A, C / q}) {
        const double d = 2.0 * tol / sq + 1e-9 * (1.0 + std::abs(t));
        bands.band(t - d, t + d);
      }
    } else if (!(-disc / (4.0 * std::abs(A)) > tol)) {
      bands.band(box.u_min, box.u_max);  // |A u^2 + B u + C| >= -disc / (4 |A|) everywhere
    }
  }
}

/// The raw bands sorted and merged into [lo_i, hi_i]; with `whole`, one band over every u.
void merge_bands(std::vector<std::pair<double, double>>& raw, bool whole, std::vector<double>& lo,
                 std::vector<double>& hi) {
  if (whole)
    raw.assign(1, {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()});
  std::sort(raw.begin(), raw.end());
  lo.clear();
  hi.clear();
  for (const auto& [l, h] : raw) {
    if (!hi.empty() && l <= hi.back()) {
      hi.back() = std::max(hi.back(), h);
    } else {
      lo.push_back(l);
      hi.push_back(h);
    }
  }
}

}  // namespace

void StereoCamera::build_segments(Segments& s, double v) const {
  const int W = config_.width;
  const double U = W + 2.0;  // |u| bound of the points queried
  s.v = v;
  s.raw.clear();
  s.cursor = 0;
  s.last_u = -std::numeric_limits<double>::infinity();
  Bands bands{s.raw, W};
  QuadRow rows[256];  // the board and at most 251 occluders (validate())
  int n_rows = 0;
  const bool below = v > config_.cy;
  const double floor_s = below ? view_height_ * config_.focal_px / (v - config_.cy) : 0.0;
  for (const Quad& q : quads_) {
    if (v < q.v_min || v > q.v_max) continue;  // classify() skips the plane on the whole row
    QuadRow r{&q,
              q.k,
              q.dn(0) + q.dn(2) * v,
              q.dn(1),
              q.nu(0) + q.nu(2) * v,
              q.nu(1),
              q.nv(0) + q.nv(2) * v,
              q.nv(1),
              std::abs(q.dn(0)) + std::abs(q.dn(2) * v) + std::abs(q.dn(1)) * U,
              std::abs(q.nu(0)) + std::abs(q.nu(2) * v) + std::abs(q.nu(1)) * U,
              std::abs(q.nv(0)) + std::abs(q.nv(2) * v) + std::abs(q.nv(1)) * U};
    bands.split(q.u_min);
    bands.split(q.u_max);
    // In front (k n.d > 0) and |N / n.d| <= half, multiplied through by n.d (sign sg in front).
    const double sg = q.k > 0.0 ? 1.0 : -1.0;
    bands.linear(-q.k * r.ad, -q.k * r.bd, kRobust * std::abs(q.k) * r.sd);
    const double tu = kRobust * (r.su + q.half_u * r.sd), tv = kRobust * (r.sv + q.half_v * r.sd);
    bands.linear(sg * (r.au - q.half_u * r.ad), sg * (r.bu - q.half_u * r.bd), tu);
    bands.linear(-sg * (r.au + q.half_u * r.ad), -sg * (r.bu + q.half_u * r.bd), tu);
    bands.linear(sg * (r.av - q.half_v * r.ad), sg * (r.bv - q.half_v * r.bd), tv);
    bands.linear(-sg * (r.av + q.half_v * r.ad), -sg * (r.bv + q.half_v * r.bd), tv);
    // Nearer than the floor: k / n.d < F.
    if (below) {
      bands.linear(sg * (q.k - floor_s * r.ad), -sg * floor_s * r.bd,
                   kRobust * (std::abs(q.k) + floor_s * r.sd));
    }
    // Depth order against every other plane on the row: k_a n.d_b - k_b n.d_a.
    for (int i = 0; i < n_rows; ++i) {
      const QuadRow& o = rows[i];
      bands.linear(q.k * o.ad - o.k * r.ad, q.k * o.bd - o.k * r.bd,
                   kRobust * (std::abs(q.k) * o.sd + std::abs(o.k) * r.sd));
    }
    rows[n_rows++] = r;
  }
  const Quad& b = quads_.front();
  if (n_rows > 0 && rows[0].quad == &b && b.cls == kBoardFront)
    circle_bands(bands, rows[0], v, config_.target.circles, circle_boxes_);
  merge_bands(s.raw, bands.whole, s.lo, s.hi);
  s.cls.assign(s.lo.size() + 1, -1);
}

int StereoCamera::segment_class(const View& view, Segments& s, double u) const {
  if (u < s.last_u) s.cursor = 0;
  s.last_u = u;
  while (s.cursor < s.hi.size() && u > s.hi[s.cursor]) ++s.cursor;
  if (s.cursor < s.lo.size() && u >= s.lo[s.cursor]) return classify(view, u, s.v);  // in a band
  int& cls = s.cls[s.cursor];
  if (cls < 0) cls = classify(view, u, s.v);
  return cls;
}

int StereoCamera::surface_at(const Eigen::Vector3d& pose, Eye eye, double u, double v) {
  const View view = make_view(pose, eye);
  build_quads(view);
  return classify(view, u, v);
}

std::vector<std::uint8_t> StereoCamera::corner_classes(const Eigen::Vector3d& pose, Eye eye, bool reference) {
  const View view = make_view(pose, eye);
  build_quads(view);
  const int W = config_.width, H = config_.height;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(W + 1) * static_cast<std::size_t>(H + 1));
  for (int y = 0; y <= H; ++y) {
    std::uint8_t* row = &out[static_cast<std::size_t>(y) * static_cast<std::size_t>(W + 1)];
    if (reference) {
      for (int x = 0; x <= W; ++x) row[x] = static_cast<std::uint8_t>(classify(view, x, y));
    } else {
      classify_row(view, y, row);
    }
  }
  return out;
}

void StereoCamera::render(const Eigen::Vector3d& robot_world_pose, vision::Image& left,
                          vision::Image& right) {
  render_eye(robot_world_pose, Eye::kLeft, left);
  render_eye(robot_world_pose, Eye::kRight, right);
}

void StereoCamera::prepare_sub_rows(SubRows& s, int y, int n) const {
  s.y = y;
  s.rows.resize(static_cast<std::size_t>(n));
  s.floor_rows = 0;
  const double step = 1.0 / n;
  const Quad& b = quads_.front();
  const double sg = b.k > 0.0 ? 1.0 : -1.0, U = config_.width + 1.0;
  for (int j = 0; j < n; ++j) {
    SubRow& r = s.rows[static_cast<std::size_t>(j)];
    const double v = y + (j + 0.5) * step;  // as in supersample()'s point tests
    r.v = v;
    r.background = v > config_.cy ? kFloor : kWall;
    s.floor_rows += r.background == kFloor;
    r.board = !(v < b.v_min || v > b.v_max);
    // As in classify_row: n.d = ad + bd u, N_u = au + bu u, N_v = av + bv u along the sub-row; in front where
    // k (n.d) > 0, on the board where |N| <= half |n.d|. The tolerances scale with the absolute terms.
    const double ad = b.dn(0) + b.dn(2) * v, bd = b.dn(1);
    const double au = b.nu(0) + b.nu(2) * v, bu = b.nu(1);
    const double av = b.nv(0) + b.nv(2) * v, bv = b.nv(1);
    const double sd = std::abs(b.dn(0)) + std::abs(b.dn(2) * v) + std::abs(bd) * U;
    const double su = std::abs(b.nu(0)) + std::abs(b.nu(2) * v) + std::abs(bu) * U;
    const double sv = std::abs(b.nv(0)) + std::abs(b.nv(2) * v) + std::abs(bv) * U;
    const double a[5] = {-b.k * ad, sg * (au - b.half_u * ad), -sg * (au + b.half_u * ad),
                         sg * (av - b.half_v * ad), -sg * (av + b.half_v * ad)};
    const double c[5] = {-b.k * bd, sg * (bu - b.half_u * bd), -sg * (bu + b.half_u * bd),
                         sg * (bv - b.half_v * bd), -sg * (bv + b.half_v * bd)};
    const double t[5] = {std::abs(b.k) * sd, su + b.half_u * sd, su + b.half_u * sd, sv + b.half_v * sd,
                         sv + b.half_v * sd};
    for (int k = 0; k < 5; ++k) {
      r.alpha[k] = a[k];
      r.beta[k] = c[k];
      r.tol[k] = kRobust * t[k];
    }
  }
  // The residuals are affine in (u, v); the tolerances grow with |v|, so the last sub-row's is the largest.
  const SubRow& top = s.rows.front();
  const SubRow& bottom = s.rows.back();
  const double first = 0.5 * step, last = (n - 0.5) * step;  // sample offsets in a pixel
  for (int k = 0; k < 5; ++k) {
    const double beta = top.beta[k];
    const double lo = std::min(top.alpha[k], bottom.alpha[k]), hi = std::max(top.alpha[k], bottom.alpha[k]);
    s.low[k] = lo + beta * (beta >= 0.0 ? first : last);
    s.high[k] = hi + beta * (beta >= 0.0 ? last : first);
    s.beta[k] = beta;
    s.tol[k] = std::max(top.tol[k], bottom.tol[k]);
  }
}

int StereoCamera::robust_class(const SubRow& r, double u) const {
  const double r0 = r.alpha[0] + r.beta[0] * u;
  if (r0 > r.tol[0]) return r.background;  // behind the camera
  if (r0 >= -r.tol[0]) return -1;
  bool near = false;
  for (int k = 1; k < 5; ++k) {
    const double rk = r.alpha[k] + r.beta[k] * u;
    if (rk > r.tol[k]) return r.background;
    near = near || rk >= -r.tol[k];
  }
  return near ? -1 : quads_.front().cls;
}

Eigen::Vector3f StereoCamera::segmented_sum(const View& view, int x, int y, int n) {
  const double step = 1.0 / n;
  if (segment_row_ != y || segment_n_ != n) {
    segment_row_ = y;
    segment_n_ = n;
    segment_sub_rows_.resize(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j)
      build_segments(segment_sub_rows_[static_cast<std::size_t>(j)], y + (j + 0.5) * step);
  }
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int j = 0; j < n; ++j) {
    Segments& seg = segment_sub_rows_[static_cast<std::size_t>(j)];
    for (int i = 0; i < n; ++i) {
      sum += class_colour_[static_cast<std::size_t>(segment_class(view, seg, x + (i + 0.5) * step))];
    }
  }
  return sum;
}

void StereoCamera::count_sub_rows(const View& view, const SubRows& s, int x, int n, int inside, int outside,
                                  int (&background)[2], int& board, Eigen::Vector3f& sum) const {
  const Quad& b = quads_.front();
  const double step = 1.0 / n;
  const double u_first = x + 0.5 * step, u_last = x + (n - 0.5) * step;
  for (const SubRow& r : s.rows) {
    const int bg = r.background == kFloor ? 1 : 0;
    if (!r.board || u_last < b.u_min || u_first > b.u_max) {
      background[bg] += n;
      continue;
    }
    int in = inside, out = outside;
    for (int k = 0; k < 5; ++k) {
      if (((in | out) >> k & 1) != 0) continue;
      const double r0 = r.alpha[k] + r.beta[k] * u_first, r1 = r.alpha[k] + r.beta[k] * u_last;
      if (r0 > r.tol[k] && r1 > r.tol[k]) {
        out |= 1 << k;
      } else if (r0 < -r.tol[k] && r1 < -r.tol[k]) {
        in |= 1 << k;
      }
    }
    if ((out & 1) != 0 || ((in & 1) != 0 && out != 0)) {
      background[bg] += n;
    } else if (in == 0x1F) {
      board += n;
    } else {
      for (int i = 0; i < n; ++i) {
        const double u = x + (i + 0.5) * step;
        int cls = robust_class(r, u);
        if (cls < 0) cls = classify(view, u, r.v);
        if (cls == kWall || cls == kFloor) {
          ++background[cls == kFloor ? 1 : 0];
        } else if (cls == b.cls) {
          ++board;
        } else {
          sum += class_colour_[static_cast<std::size_t>(cls)];
        }
      }
    }
  }
}

Eigen::Vector3f StereoCamera::supersample(const View& view, int x, int y, int n) {
  const double step = 1.0 / n;
  // The sum of the samples' colours is a sum of small integers, exact in any order; so is counting them.
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  // The constraints decide between background and board only: occluders and circles (their boxes) and a floor
  // that could hide the board leave the pixel to classify() at every sample. Outside the board's box there
  // are no circles. The boxes here are those of the row (colour_row).
  const Quad& b = quads_.front();
  const double u_first = x + 0.5 * step, u_last = x + (n - 0.5) * step;  // the first and last sample
  const double v_first = y + 0.5 * step, v_last = y + (n - 0.5) * step;
  const bool off_board = u_last < b.u_min || u_first > b.u_max || v_last < b.v_min || v_first > b.v_max;
  bool simple = off_board || board_over_floor_;
  for (const Box* o : row_occluders_) simple = simple && !o->reaches_column(x);
  if (!off_board) {
    for (std::size_t k : row_circles_) {
      simple = simple && !(x + 1 >= circle_boxes_[k].u_min && x <= circle_boxes_[k].u_max);
    }
  }
  if (!simple) return segmented_sum(view, x, y, n) / static_cast<float>(n * n);
  SubRows& s = n == kEdgeSamples ? edge_sub_rows_ : circle_sub_rows_;
  if (s.y != y || s.rows.size() != static_cast<std::size_t>(n)) prepare_sub_rows(s, y, n);
  int background[2] = {0, 0}, board = 0;  // samples on the wall, the floor, the board
  const auto all_background = [&] {
    background[0] = (n - s.floor_rows) * n;
    background[1] = s.floor_rows * n;
  };
  // Every residual is affine in (u, v): its signs at the four outer samples hold for all samples between.
  // Behind the camera, or in front and outside an edge: background; in front and inside all: board.
  int inside = 0, outside = 0;
  if (off_board) {
    outside = 1;  // outside the board's box classify() does not test the board
  } else {
    for (int k = 0; k < 5; ++k) {
      const double lo = s.low[k] + s.beta[k] * x, hi = s.high[k] + s.beta[k] * x;
      outside |= static_cast<int>(lo > s.tol[k]) << k;
      inside |= static_cast<int>(hi < -s.tol[k]) << k;
    }
  }
  if ((outside & 1) != 0 || ((inside & 1) != 0 && outside != 0)) {
    all_background();
  } else if (inside == 0x1F) {
    board = n * n;
  } else {
    count_sub_rows(view, s, x, n, inside, outside, background, board, sum);
  }
  sum += static_cast<float>(background[0]) * class_colour_[kWall] +
         static_cast<float>(background[1]) * class_colour_[kFloor] +
         static_cast<float>(board) * class_colour_[static_cast<std::size_t>(b.cls)];
  return sum / static_cast<float>(n * n);
}

bool StereoCamera::edge_levels(int y, std::uint8_t* out) const {
  const auto cw = static_cast<std::size_t>(config_.width + 1);
  const std::uint8_t* r0 = &corner_class_[static_cast<std::size_t>(y) * cw];
  return edge_level_row(r0, r0 + cw, config_.width, kFirstCircle,
                        static_cast<std::uint8_t>(config_.target.circles.size()), out);
}

void StereoCamera::fill_run(int x0, int x1, std::uint8_t cls) {
  const float* run = &class_run_[static_cast<std::size_t>(cls) * 3 * kRunPixels];
  std::uint8_t* tag = colour_tag_.data();
  int x = x0;
  while (x < x1) {
    // Skip the pixels that show cls already, eight tags at a time.
    if constexpr (std::endian::native == std::endian::little) {
      const std::uint64_t all = 0x0101010101010101ULL * cls;
      for (std::uint64_t w = 0; x + 8 <= x1; x += 8) {
        std::memcpy(&w, tag + x, sizeof w);
        if ((w ^= all) != 0) {
          x += std::countr_zero(w) / 8;
          break;
        }
      }
    }
    while (x < x1 && tag[x] == cls) ++x;
    if (x == x1) return;
    int end = x + 1;
    while (end < x1 && tag[end] != cls) ++end;
    float* p = row_colour_.data() + 3 * static_cast<std::size_t>(x);
    std::memset(tag + x, cls, static_cast<std::size_t>(end - x));
    int len = end - x;
    for (; len >= kRunPixels; len -= kRunPixels, p += 3 * kRunPixels) {
      std::memcpy(p, run, 3 * kRunPixels * sizeof(float));
    }
    std::memcpy(p, run, 3 * static_cast<std::size_t>(len) * sizeof(float));
    x = end;
  }
}

void StereoCamera::collect_row_boxes(int y) {
  row_occluders_.clear();
  row_near_occluders_.clear();
  row_circles_.clear();
  for (std::size_t k = 1; k < quads_.size(); ++k) {
    const Quad& q = quads_[k];
    if (q.near.reaches_row(y)) {
      row_occluders_.push_back(&q.near);
      row_near_occluders_.push_back(q.near_image.strip(y, y + 1.0));
    }
    if (q.far.reaches_row(y)) row_occluders_.push_back(&q.far);
  }
  for (std::size_t k = 0; k < circle_boxes_.size(); ++k) {
    if (circle_boxes_[k].reaches_row(y)) row_circles_.push_back(k);
  }
}

void StereoCamera::colour_row(const View& view, int y, const std::uint8_t* level) {
  const int W = config_.width;
  const auto cw = static_cast<std::size_t>(W + 1);
  const std::uint8_t* corners = &corner_class_[static_cast<std::size_t>(y) * cw];
  const int n_circles = static_cast<int>(config_.target.circles.size());
  const auto is_circle = [n_circles](int c) { return c >= kFirstCircle && c < kFirstCircle + n_circles; };
  // The circle whose exact coverage gives pixel (x, y), or -1: all four corners on the board front or on that
  // one circle (the board is convex in the image, so the whole pixel is on it), exactly one circle box and no
  // occluder's near part reaching into the pixel (a far part is behind the board all over it).
  const auto single_circle = [&](int x) {
    const int cs[4] = {corners[x], corners[x + 1], corners[cw + static_cast<std::size_t>(x)],
                       corners[cw + static_cast<std::size_t>(x) + 1]};
    for (int c : cs) {
      if (c != kBoardFront && !is_circle(c)) return -1;
    }
    for (const auto& [lo, hi] : row_near_occluders_) {
      if (x + 1 >= lo && x <= hi) return -1;
    }
    int found = -1;
    for (std::size_t k : row_circles_) {
      const Box& b = circle_boxes_[k];
      if (x + 1 < b.u_min || x > b.u_max) continue;
      if (found >= 0) return -1;
      found = static_cast<int>(k);
    }
    for (int c : cs) {
      if (is_circle(c) && c != kFirstCircle + found) return -1;
    }
    return found;
  };

  if (level == nullptr) {
    fill_run(0, W, corners[0]);
    return;
  }
  collect_row_boxes(y);
  int x = 0;
  while (x < W) {
    if (level[x] == 0) {
      // A run of uniform pixels: all of one class (neighbours share two corners).
      int end = x + 1;
      if constexpr (std::endian::native == std::endian::little) {
        for (std::uint64_t w = 0; end + 8 <= W; end += 8) {
          std::memcpy(&w, level + end, sizeof w);
          if (w != 0) {
            end += std::countr_zero(w) / 8;
            break;
          }
        }
      }
      while (end < W && level[end] == 0) ++end;
      fill_run(x, end, corners[x]);
      x = end;
      continue;
    }
    Eigen::Vector3f colour;
    if (int ci = level[x] == 2 ? single_circle(x) : -1; ci >= 0) {
      const auto a = static_cast<float>(cached_circle_coverage(x, y, static_cast<std::size_t>(ci)));
      colour = a * class_colour_[static_cast<std::size_t>(kFirstCircle + ci)] +
               (1.0f - a) * class_colour_[kBoardFront];
    } else {
      colour = supersample(view, x, y, level[x] == 2 ? config_.supersampling : kEdgeSamples);
    }
    float* c = row_colour_.data() + 3 * static_cast<std::size_t>(x);
    c[0] = colour(0);
    c[1] = colour(1);
    c[2] = colour(2);
    colour_tag_[static_cast<std::size_t>(x)] = kComputedTag;
    ++x;
  }
}

void StereoCamera::render_eye(const Eigen::Vector3d& pose, Eye eye, vision::Image& out) {
  if (lens_) {
    lens_->render_eye(pose, eye, out);
    return;
  }
  const int W = config_.width, H = config_.height;
  out.resize(W, H);
  const View view = make_view(pose, eye);
  build_quads(view);
  for (CircleRow& c : circle_rows_) c.y = -1;
  edge_sub_rows_.y = circle_sub_rows_.y = -1;
  segment_row_ = -1;

  // Surface class at every pixel corner.
  const auto cw = static_cast<std::size_t>(W + 1);
  corner_class_.resize(cw * static_cast<std::size_t>(H + 1));
  for (int y = 0; y <= H; ++y) classify_row(view, y, &corner_class_[static_cast<std::size_t>(y) * cw]);

  // Edge level per pixel: 0 uniform corners, 1 an edge between other surfaces, 2 a circle edge; then the
  // maximum over each 3 x 3 neighbourhood, which also catches an edge bulging into a pixel between two
  // corners of the same class. Three rows of levels in a ring, then the vertical and the full maximum.
  const auto pw = static_cast<std::size_t>(W);
  level_rows_.resize(5 * pw);
  const auto ring = [&](int y) { return &level_rows_[static_cast<std::size_t>(y % 3) * pw]; };
  bool edges[3] = {};  // per ring row: any edge pixel
  std::uint8_t* vertical = &level_rows_[3 * pw];
  std::uint8_t* dilated = &level_rows_[4 * pw];
  edges[0] = edge_levels(0, ring(0));
  row_colour_.resize(3 * pw);
  colour_tag_.assign(pw, kComputedTag);
  const float* table = noisy_ ? noise_table_.data() : nullptr;
  for (int y = 0; y < H; ++y) {
    if (y + 1 < H) edges[(y + 1) % 3] = edge_levels(y + 1, ring(y + 1));
    const int above = y > 0 ? y - 1 : y, below = y + 1 < H ? y + 1 : y;
    if (edges[above % 3] || edges[y % 3] || edges[below % 3]) {
      dilate_row(ring(above), ring(y), ring(below), pw, vertical, dilated);
      colour_row(view, y, dilated);
    } else {
      colour_row(view, y, nullptr);  // one class across the row
    }
    detail::output_row(simd_level_, row_colour_.data(), channel_gain_.data(), table, rng_state_,
                       out.pixel(0, y), 3 * pw, row_scratch_);
  }
}

std::optional<Eigen::Vector2d> StereoCamera::project(const Eigen::Vector3d& pose, Eye eye,
                                                     const Eigen::Vector3d& world_point) const {
  if (lens_) return lens_->project(pose, eye, world_point);
  const View view = make_view(pose, eye);
  const Eigen::Vector3d d = world_point - view.centre;
  const double Z = d.dot(view.z_axis);
  if (!(Z > 1e-9)) return std::nullopt;
  return Eigen::Vector2d(config_.cx + config_.focal_px * d.dot(view.x_axis) / Z,
                         config_.cy + config_.focal_px * d.dot(view.y_axis) / Z);
}

Eigen::Vector3d StereoCamera::circle_centre(std::size_t i) const {
  const PlanarTarget& t = config_.target;
  const TargetCircle& c = t.circles.at(i);
  return Eigen::Vector3d(t.position.x(), t.position.y(), t.centre_height) + c.u * board_right(t.facing) +
         c.v * Eigen::Vector3d(0.0, 0.0, 1.0);
}

bool StereoCamera::target_visible(const Eigen::Vector3d& pose, double margin_px) const {
  const PlanarTarget& t = config_.target;
  const Eigen::Vector3d n = board_normal(t.facing), eu = board_right(t.facing), ev(0.0, 0.0, 1.0);
  const Eigen::Vector3d p0(t.position.x(), t.position.y(), t.centre_height);
  for (Eye eye : {Eye::kLeft, Eye::kRight}) {
    if (n.dot(make_view(pose, eye).centre - p0) <= 0.0) return false;  // behind the board
    for (const TargetCircle& c : t.circles) {
      for (int k = 0; k < 32; ++k) {
        const double a = 2.0 * 3.141592653589793 * k / 32.0;
        const Eigen::Vector3d p =
            p0 + (c.u + c.radius * std::cos(a)) * eu + (c.v + c.radius * std::sin(a)) * ev;
        const auto uv = project(pose, eye, p);
        if (!uv || uv->x() < margin_px || uv->y() < margin_px || uv->x() > config_.width - margin_px ||
            uv->y() > config_.height - margin_px) {
          return false;
        }
      }
    }
  }
  return true;
}

}  // namespace diffbot::sim
